#include "safeplan/base/input_file.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "safeplan/base/error.hpp"

namespace safeplan {

std::string readInputFile(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw InputError(path, 0, "", "cannot open " + what + ": it does not exist");
  if (fs::is_directory(status)) throw InputError(path, 0, "", "is not a regular file but a directory, expected " + what);
  // A FIFO or a character device (/dev/stdin, a shell's <(...)) streams its bytes like a file.
  if (!fs::is_regular_file(status) && !fs::is_fifo(status) && !fs::is_character_file(status)) {
    throw InputError(path, 0, "", "is not a regular file, expected " + what);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open " + what);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path, 0, "", "cannot read " + what);
  return bytes;
}

}  // namespace safeplan
