#include "safeplan/base/atomic_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include <unistd.h>

#include "safeplan/base/error.hpp"

namespace safeplan {

AtomicFile::AtomicFile(std::string target, std::string field) : target_(std::move(target)), field_(std::move(field)) {
  const std::filesystem::path t(target_);
  std::string name = ".";  // appended piece by piece: GCC 12 -O3 reports a false -Wrestrict otherwise
  name += t.filename().string();
  name += ".tmp";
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
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) throw InputError(target_, 0, field_, "cannot move the file into place: " + ec.message());
  committed_ = true;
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
