#include "common.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "safeplan/error.hpp"

namespace safeplan::cli {

void writeWhole(const std::string& path, const std::string& text, const std::string& field) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::string tmp_name = ".";  // appended piece by piece: GCC 12 -O3 reports a false -Wrestrict otherwise
  tmp_name += target.filename().string();
  tmp_name += ".tmp";
  tmp_name += std::to_string(::getpid());
  const fs::path tmp = target.parent_path() / tmp_name;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, 0, field, "cannot write the output file (does its folder exist?)");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw InputError(path, 0, field, "writing the output file failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path, 0, field, "cannot move the output file into place: " + ec.message());
  }
}

}  // namespace safeplan::cli
