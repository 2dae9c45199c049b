#pragma once
// The one way an input file is read: whole, as bytes, with every failure an InputError that
// names the file (issue 13, item 3: a directory where a file was expected made the streams
// throw std::ios_base::failure from deep inside a parser).
#include <string>

namespace safeplan {

/// The bytes of the file at `path`. `what` says what the file was expected to be ("the URDF
/// file", "the plan file"...). Fails, naming the file, when it does not exist, is a
/// directory or anything else that is not a regular file, cannot be opened or cannot be read.
std::string readInputFile(const std::string& path, const std::string& what);

}  // namespace safeplan
