#include "safeplan/base/folder_output.hpp"

#include <filesystem>
#include <system_error>
#include <utility>
#include <vector>

#include <unistd.h>

#include "safeplan/base/error.hpp"
#include "safeplan/base/interrupt_cleanup.hpp"
#include "safeplan/base/output_target.hpp"
#include "stale_temporaries.hpp"

namespace safeplan {
namespace {
namespace fs = std::filesystem;
const std::string kPrefix = ".safeplan.tmp";
}  // namespace

FolderOutput::FolderOutput(std::string folder, std::string field) : folder_(std::move(folder)), field_(std::move(field)) {
  std::error_code ec;
  if (folder_.empty()) throw InputError("command line", 0, field_, "expected a folder name, got ''");
  fs::create_directories(folder_, ec);
  if (!fs::is_directory(folder_)) {
    throw InputError(folder_, 0, field_, "cannot create the folder" + (ec ? ": " + ec.message() : std::string()));
  }
  internal::removeStaleTemporaries(folder_, kPrefix);
  temporary_ = (fs::path(folder_) / (kPrefix + std::to_string(::getpid()))).string();
  fs::remove_all(temporary_, ec);  // a folder of a process that had this number before
  if (!fs::create_directory(temporary_, ec)) {
    throw InputError(folder_, 0, field_, "cannot write in the folder: " + ec.message());
  }
  internal::registerTemporary(temporary_, true);
}

FolderOutput::~FolderOutput() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(temporary_, ignored);
  }
  internal::unregisterTemporary(temporary_);
}

void FolderOutput::commit() {
  std::error_code ec;
  std::vector<fs::path> files;
  for (fs::directory_iterator it(temporary_, ec), end; !ec && it != end; it.increment(ec)) files.push_back(it->path());
  if (ec) throw InputError(folder_, 0, field_, "cannot list the written files: " + ec.message());
  // Checked for all before any moves: the commit does all or, for this reason, nothing.
  for (const fs::path& f : files) refuseToReplaceNonRegular((fs::path(folder_) / f.filename()).string(), field_);
  for (const fs::path& f : files) {
    fs::rename(f, fs::path(folder_) / f.filename(), ec);
    if (ec) throw InputError(folder_, 0, field_, "cannot move " + f.filename().string() + " into place: " + ec.message());
  }
  fs::remove(temporary_, ec);
  committed_ = true;
  internal::unregisterTemporary(temporary_);
}

}  // namespace safeplan
