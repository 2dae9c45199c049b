#pragma once
// Temporaries that processes killed before their commit left behind (issue 13, item 15).
#include <filesystem>
#include <string>

namespace safeplan::internal {

/// Removes the entries of `folder` named `prefix` followed by the number of a process that no
/// longer exists: regular files, and folders with what is in them (a symbolic link or a
/// device is never touched). A live process's temporary, and this process's, stay.
void removeStaleTemporaries(const std::filesystem::path& folder, const std::string& prefix);

}  // namespace safeplan::internal
