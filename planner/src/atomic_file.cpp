#include "safeplan/atomic_file.hpp"

#include <cstdio>
#include <filesystem>
#include <system_error>
#include <utility>

#include <unistd.h>

#include "safeplan/error.hpp"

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
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) throw InputError(target_, 0, field_, "cannot move the file into place: " + ec.message());
  committed_ = true;
}

}  // namespace safeplan
