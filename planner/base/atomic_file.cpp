#include "safeplan/base/atomic_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "safeplan/base/error.hpp"
#include "safeplan/base/interrupt_cleanup.hpp"
#include "safeplan/base/output_target.hpp"
#include "stale_temporaries.hpp"

namespace safeplan {
namespace {

// fsync of a path; `directory`: the folder of a rename (some file systems cannot sync one:
// EINVAL is no failure there).
bool sync(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (directory ? O_DIRECTORY : 0));
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0 || (directory && errno == EINVAL);
  ::close(fd);
  return ok;
}

}  // namespace

AtomicFile::AtomicFile(std::string target, std::string field) : target_(std::move(target)), field_(std::move(field)) {
  const std::filesystem::path t(target_);
  std::string prefix = ".";  // appended piece by piece: GCC 12 -O3 reports a false -Wrestrict otherwise
  prefix += t.filename().string();
  prefix += ".tmp";
  // The temporaries of this target that killed processes left (".NAME.tmpPID", PID dead)
  // go when the next writer of the same target starts.
  internal::removeStaleTemporaries(t.parent_path(), prefix);
  std::string name = prefix;
  name += std::to_string(::getpid());
  temporary_ = (t.parent_path() / name).string();
  internal::registerTemporary(temporary_, false);
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temporary_.c_str());
  internal::unregisterTemporary(temporary_);
}

void AtomicFile::commit() {
  std::error_code ec;
  refuseToReplaceNonRegular(target_, field_);  // what may have appeared since the check
  // The bytes reach the disk before the name does, and the name before commit() returns: a
  // power loss cannot leave a renamed empty file (issue 13, item 15).
  if (!sync(temporary_, false)) {
    throw InputError(target_, 0, field_, std::string("cannot flush the output file to disk: ") + std::strerror(errno));
  }
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) throw InputError(target_, 0, field_, "cannot move the file into place: " + ec.message());
  committed_ = true;
  internal::unregisterTemporary(temporary_);
  const std::filesystem::path parent = std::filesystem::path(target_).parent_path();
  if (!sync(parent.empty() ? "." : parent.string(), true)) {
    throw InputError(target_, 0, field_, std::string("cannot flush the output's folder to disk: ") + std::strerror(errno));
  }
}

void writeFileAtomically(const std::string& target, const std::string& text, const std::string& field) {
  AtomicFile file(target, field);
  {
    std::ofstream out(file.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(target, 0, field, std::string("cannot write the output file: ") + std::strerror(errno));
    errno = 0;
    out << text;
    out.flush();
    // errno as the failed write left it: a full disk (ENOSPC) or a size limit (EFBIG).
    if (!out) {
      throw InputError(target, 0, field,
                       std::string("writing the output file failed") + (errno != 0 ? std::string(": ") + std::strerror(errno) : ""));
    }
  }
  file.commit();
}

}  // namespace safeplan
