#include "safeplan/base/output_target.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "safeplan/base/atomic_file.hpp"
#include "safeplan/base/error.hpp"

namespace safeplan {

void refuseToReplaceNonRegular(const std::string& path, const std::string& field) {
  std::error_code ec;
  const std::filesystem::file_status there = std::filesystem::symlink_status(path, ec);
  if (!ec && std::filesystem::exists(there) && !std::filesystem::is_regular_file(there)) {
    throw InputError(path, 0, field, "exists and is not a regular file; not replaced");
  }
}

void checkOutputFile(const std::string& target, const std::string& field, bool standard_output_allowed) {
  namespace fs = std::filesystem;
  if (isStandardOutput(target)) {
    if (standard_output_allowed) return;
    throw InputError("command line", 0, field, "expected a file name (standard output, '-', takes only text outputs)");
  }
  if (target.empty()) throw InputError("command line", 0, field, "expected a file name, got ''");
  refuseToReplaceNonRegular(target, field);
  std::error_code ec;
  const fs::path folder = fs::path(target).parent_path();
  const fs::file_status folder_status = fs::status(folder.empty() ? fs::path(".") : folder, ec);
  if (ec || !fs::is_directory(folder_status)) {
    throw InputError(target, 0, field, "cannot write here: its folder does not exist");
  }
  // A probe beside the target: permissions, a read-only file system, a full inode table.
  std::string name = ".";  // appended piece by piece: GCC 12 -O3 reports a false -Wrestrict otherwise
  name += fs::path(target).filename().string();
  name += ".probe";
  name += std::to_string(::getpid());
  const std::string probe = (folder / name).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int error = errno;
    throw InputError(target, 0, field, std::string("cannot write here: ") + std::strerror(error));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

void writeTextOutput(const std::string& target, const std::string& text, const std::string& field) {
  if (!isStandardOutput(target)) {
    writeFileAtomically(target, text, field);
    return;
  }
  std::cout << text << std::flush;
  if (!std::cout) throw InputError("standard output", 0, field, "writing the output failed");
}

}  // namespace safeplan
