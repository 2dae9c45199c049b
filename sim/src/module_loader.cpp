// Finds and loads a plug-in module of safeplan_sim (module_loader.hpp).
#include "module_loader.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace safeplan::sim {
namespace {

namespace fs = std::filesystem;

// Where to look, in order (module_loader.hpp).
std::vector<std::string> candidates(const ModuleSearch& s) {
  if (const char* explicit_path = std::getenv(s.env_var); explicit_path && *explicit_path) return {explicit_path};
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back((exe.parent_path() / s.file).string());
  if (s.build_path && (out.empty() || out.front() != s.build_path)) out.push_back(s.build_path);
  return out;
}

const void* tryLoad(const ModuleSearch& s, CallEntry call_entry, const std::string& path, std::string* why) {
  if (::access(path.c_str(), F_OK) != 0) {
    *why = "no such file";
    return nullptr;
  }
  // RTLD_LOCAL: the module's libraries' symbols (Mesa's and LLVM's, Bullet's) stay out of the
  // process's global scope. RTLD_NODELETE: never unloaded (Mesa keeps state past its
  // contexts; LeakSanitizer's report of what a library keeps, suppressed by library name in
  // the tests, needs the library still mapped at exit).
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!handle) {
    const char* e = ::dlerror();
    *why = e ? e : "dlopen failed";
    return nullptr;
  }
  void* entry = ::dlsym(handle, s.entry);
  if (!entry) {
    *why = std::string("no symbol ") + s.entry;
    return nullptr;
  }
  const void* table = call_entry(entry);
  std::uint32_t version = 0;
  if (table) std::memcpy(&version, table, sizeof version);  // every table starts with its version
  if (!table || version != s.version) {
    *why = "built from another version of safeplan (module interface " + std::to_string(version) + ", expected " +
           std::to_string(s.version) + ")";
    return nullptr;
  }
  return table;
}

}  // namespace

const void* openModule(const ModuleSearch& s, CallEntry call_entry) {
  std::string tried;
  for (const std::string& path : candidates(s)) {
    std::string why;
    if (const void* table = tryLoad(s, call_entry, path, &why)) return table;
    tried += (tried.empty() ? "" : "; ") + path + ": " + why;
  }
  throw std::runtime_error(std::string(s.what) + ": cannot load the module " + s.file + " (" + tried +
                           "); it is built with safeplan (target " + s.target + "), or set " + s.env_var +
                           " to its path");
}

}  // namespace safeplan::sim
