// Finds and loads the OSMesa rendering module (render_module.hpp) the first time a Renderer
// is made; the search is module_loader's, shared with the physics module.
#include "render_module.hpp"

#include "module_loader.hpp"

namespace safeplan::sim {

const SafeplanRenderModule& loadRenderModule() {
#ifdef SAFEPLAN_RENDER_MODULE_PATH
  constexpr const char* kBuildPath = SAFEPLAN_RENDER_MODULE_PATH;
#else
  constexpr const char* kBuildPath = nullptr;
#endif
  static ModuleLoader<SafeplanRenderModule> loader({"libsafeplan_render_osmesa.so", "SAFEPLAN_RENDER_MODULE", kBuildPath,
                                                    "safeplan_render_osmesa", "OSMesa renderer", kRenderModuleEntry,
                                                    kRenderModuleVersion});
  return loader.get();
}

}  // namespace safeplan::sim
