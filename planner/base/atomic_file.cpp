#include "safeplan/base/atomic_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "safeplan/base/error.hpp"

namespace safeplan {
namespace {

// Temporaries of `target` that processes killed before their rename left behind
// (".NAME.tmpPID" whose process no longer exists; issue 13, item 15), removed when the next
// writer of the same target starts. A live process's temporary is left alone.
void removeStaleTemporaries(const std::filesystem::path& target, const std::string& prefix) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 10 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long long number = std::stoll(digits);
    if (number <= 0 || number > 2147483647) continue;
    const auto pid = static_cast<pid_t>(number);
    if (pid == ::getpid()) continue;
    if (::kill(pid, 0) == -1 && errno == ESRCH) {
      std::error_code ignored;
      if (fs::is_regular_file(fs::symlink_status(it->path(), ignored))) fs::remove(it->path(), ignored);
    }
  }
}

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
  removeStaleTemporaries(t, prefix);
  std::string name = prefix;
  name += std::to_string(::getpid());
  temporary_ = (t.parent_path() / name).string();
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temporary_.c_str());
}

void AtomicFile::commit() {
  std::error_code ec;
  // Only a regular file is ever replaced: a symbolic link, a folder or a device at the
  // target stays as it is (symlink_status: the link itself, not what it points to).
  const auto existing = std::filesystem::symlink_status(target_, ec);
  if (!ec && std::filesystem::exists(existing) && !std::filesystem::is_regular_file(existing)) {
    throw InputError(target_, 0, field_, "exists and is not a regular file; not replaced");
  }
  // The bytes reach the disk before the name does, and the name before commit() returns: a
  // power loss cannot leave a renamed empty file (issue 13, item 15).
  if (!sync(temporary_, false)) {
    throw InputError(target_, 0, field_, std::string("cannot flush the output file to disk: ") + std::strerror(errno));
  }
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) throw InputError(target_, 0, field_, "cannot move the file into place: " + ec.message());
  committed_ = true;
  const std::filesystem::path parent = std::filesystem::path(target_).parent_path();
  if (!sync(parent.empty() ? "." : parent.string(), true)) {
    throw InputError(target_, 0, field_, std::string("cannot flush the output's folder to disk: ") + std::strerror(errno));
  }
}

void writeFileAtomically(const std::string& target, const std::string& text, const std::string& field) {
  AtomicFile file(target, field);
  {
    std::ofstream out(file.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(target, 0, field, "cannot write the output file (does its folder exist?)");
    out << text;
    out.flush();
    if (!out) throw InputError(target, 0, field, "writing the output file failed");
  }
  file.commit();
}

}  // namespace safeplan
