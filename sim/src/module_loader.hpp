#pragma once
// Finding and opening safeplan_sim's plug-in modules (issue 11): the OSMesa renderer
// (render_module.hpp) and the Bullet physics (physics_module.hpp). Each is a CMake MODULE
// library loaded with dlopen() the first time it is needed, so that a process that never
// draws or simulates (`safeplan plan`, which must reach planning within 30 ms of exec) does
// not pay the dynamic loader for their libraries. Both are found the same way, here.
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <type_traits>

namespace safeplan::sim {

/// What to look for and how to tell the user when it is missing.
struct ModuleSearch {
  const char* file;        ///< file name, e.g. "libsafeplan_render_osmesa.so"
  const char* env_var;     ///< when set (and not empty), the only place looked at
  const char* build_path;  ///< where the build put it (CMake's $<TARGET_FILE>), or null
  const char* target;      ///< the CMake target that builds it, for the error
  const char* what;        ///< what needs it, for the error: "OSMesa renderer"
  const char* entry;       ///< the one exported symbol: a function returning the module's table
  std::uint32_t version;   ///< the interface version the table must start with
};

/// Calls a module's entry symbol (a `const Table* (*)()`) and returns its table.
using CallEntry = const void* (*)(void* symbol);

/// The table returned by the entry of the first candidate that loads and has the right
/// version, looking at $env_var if it is set (and nowhere else then), else next to the
/// running executable, else at build_path. The library is never unloaded (RTLD_NODELETE).
/// Throws std::runtime_error naming every place tried and why it failed.
const void* openModule(const ModuleSearch& search, CallEntry call_entry);

/// A module loaded on the first get() and kept for the life of the process; thread-safe. A
/// failed load is not remembered: a later get() looks again (the module may have been built
/// or installed since).
template <class Table>
class ModuleLoader {
  // openModule() reads the version as the table's first member.
  static_assert(std::is_standard_layout_v<Table>, "a module's table is a plain C struct");
  static_assert(offsetof(Table, version) == 0, "a module's table starts with its version");

 public:
  explicit ModuleLoader(const ModuleSearch& search) : search_(search) {}
  const Table& get() {
    const std::lock_guard lock(mutex_);
    if (!loaded_) loaded_ = static_cast<const Table*>(openModule(search_, &callEntry));
    return *loaded_;
  }

 private:
  // The entry is called through its own type (calling it through another is undefined).
  static const void* callEntry(void* symbol) { return reinterpret_cast<const Table* (*)()>(symbol)(); }

  ModuleSearch search_;
  std::mutex mutex_;
  const Table* loaded_ = nullptr;
};

}  // namespace safeplan::sim
