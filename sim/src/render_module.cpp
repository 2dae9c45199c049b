// Finds and loads the OSMesa rendering module (render_module.hpp) the first time a Renderer
// is made.
#include "render_module.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace safeplan::sim {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModuleFile = "libsafeplan_render_osmesa.so";

// Where to look, in order (render_module.hpp).
std::vector<std::string> candidates() {
  if (const char* explicit_path = std::getenv("SAFEPLAN_RENDER_MODULE"); explicit_path && *explicit_path) {
    return {explicit_path};
  }
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back((exe.parent_path() / kModuleFile).string());
#ifdef SAFEPLAN_RENDER_MODULE_PATH
  if (out.empty() || out.front() != SAFEPLAN_RENDER_MODULE_PATH) out.push_back(SAFEPLAN_RENDER_MODULE_PATH);
#endif
  return out;
}

const SafeplanRenderModule* tryLoad(const std::string& path, std::string* why) {
  if (::access(path.c_str(), F_OK) != 0) {
    *why = "no such file";
    return nullptr;
  }
  // RTLD_LOCAL: Mesa's and LLVM's symbols stay out of the process's global scope.
  // RTLD_NODELETE: never unloaded (Mesa keeps state past its contexts; LeakSanitizer's report
  // of it, suppressed by library name in the tests, needs the library still mapped).
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!handle) {
    const char* e = ::dlerror();
    *why = e ? e : "dlopen failed";
    return nullptr;
  }
  using Entry = const SafeplanRenderModule* (*)();
  const auto entry = reinterpret_cast<Entry>(::dlsym(handle, kRenderModuleEntry));
  if (!entry) {
    *why = std::string("no symbol ") + kRenderModuleEntry;
    return nullptr;
  }
  const SafeplanRenderModule* module = entry();
  if (!module || module->version != kRenderModuleVersion) {
    *why = "built from another version of safeplan (module interface " + std::to_string(module ? module->version : 0) +
           ", expected " + std::to_string(kRenderModuleVersion) + ")";
    return nullptr;
  }
  return module;
}

}  // namespace

const SafeplanRenderModule& loadRenderModule() {
  static std::mutex mutex;
  static const SafeplanRenderModule* loaded = nullptr;
  const std::lock_guard lock(mutex);
  if (loaded) return *loaded;
  std::string tried;
  for (const std::string& path : candidates()) {
    std::string why;
    if ((loaded = tryLoad(path, &why))) return *loaded;
    tried += (tried.empty() ? "" : "; ") + path + ": " + why;
  }
  // Not cached: a later call looks again (the module may have been built or installed since).
  throw std::runtime_error("OSMesa renderer: cannot load the rendering module " + std::string(kModuleFile) + " (" + tried +
                           "); it is built with safeplan (target safeplan_render_osmesa), or set SAFEPLAN_RENDER_MODULE "
                           "to its path");
}

}  // namespace safeplan::sim
