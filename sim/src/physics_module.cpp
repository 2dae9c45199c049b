// Finds and loads the Bullet physics module (physics_module.hpp) the first time a
// PhysicsWorld is made; the search is module_loader's, shared with the render module.
#include "physics_module.hpp"

#include "module_loader.hpp"

namespace safeplan::sim {

const SafeplanPhysicsModule& loadPhysicsModule() {
#ifdef SAFEPLAN_PHYSICS_MODULE_PATH
  constexpr const char* kBuildPath = SAFEPLAN_PHYSICS_MODULE_PATH;
#else
  constexpr const char* kBuildPath = nullptr;
#endif
  static ModuleLoader<SafeplanPhysicsModule> loader({"libsafeplan_physics_bullet.so", "SAFEPLAN_PHYSICS_MODULE", kBuildPath,
                                                     "safeplan_physics_bullet", "Bullet physics", kPhysicsModuleEntry,
                                                     kPhysicsModuleVersion});
  return loader.get();
}

}  // namespace safeplan::sim
