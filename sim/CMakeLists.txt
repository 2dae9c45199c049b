# The physics harness (issue 5): time parameterization (rest to rest, and time-optimal
# along blends: issue 14), the Bullet world, measurement,
# SIM.json, the OSMesa renderer, frames and stills. PLAN.json is read by safeplan_ompl.
add_library(safeplan_sim STATIC
  src/commanded_trajectory.cpp
  src/frame_recorder.cpp
  src/measurement.cpp
  src/module_loader.cpp
  src/physics_module.cpp
  src/physics_world.cpp
  src/png_writer.cpp
  src/render_module.cpp
  src/renderer.cpp
  src/sim_report.cpp
  src/simulation.cpp
  src/still_frame.cpp
  src/time_optimal_trajectory.cpp
  src/time_parameterization.cpp
)
target_include_directories(safeplan_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(safeplan_sim
  PUBLIC safeplan_ompl nlohmann_json::nlohmann_json
  PRIVATE safeplan_warnings nlohmann_json::nlohmann_json)
target_link_libraries(safeplan_sim PRIVATE PNG::PNG ${CMAKE_DL_LIBS})

# The plug-in modules below need nothing of the project: each is a plain C interface
# (src/render_module.hpp, src/physics_module.hpp) that safeplan_sim loads with dlopen() when
# first needed (src/module_loader.hpp), found next to the executable or at the path baked in
# here (tests and benchmarks run from the build tree). Processes that never draw or simulate
# (safeplan plan above all, with its 30 ms startup target of issue 11) load neither.

# Off-screen rendering: OSMesa only (never libGL before it, see the Debian stack notes) and
# GLU, in a module of their own that the Renderer loads when the first one is made: OSMesa
# brings libLLVM and a dozen more libraries, about 80 ms at every start of a process that
# links it, and most processes (safeplan plan) never draw.
add_library(safeplan_render_osmesa MODULE src/osmesa_module.cpp)
target_link_libraries(safeplan_render_osmesa PRIVATE PkgConfig::OSMESA PkgConfig::GLU safeplan_warnings)
set_target_properties(safeplan_render_osmesa PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
# (Not in the clang fuzz build: its static ASan runtime is the executable's, not the module's.)
target_link_options(safeplan_render_osmesa PRIVATE $<$<NOT:$<BOOL:${SAFEPLAN_FUZZ}>>:-Wl,--no-undefined>)
target_compile_definitions(safeplan_sim PRIVATE
  SAFEPLAN_RENDER_MODULE_PATH="$<TARGET_FILE:safeplan_render_osmesa>")
# Whatever links safeplan_sim can render, so the module is built with it.
add_dependencies(safeplan_sim safeplan_render_osmesa)

# Physics: Bullet (CMake's FindBullet, the float build), every call of it in a module of its
# own that the first PhysicsWorld loads: mapping and relocating libBulletDynamics,
# libBulletCollision and libLinearMath took about 3 ms of every process start, a tenth of the
# 30 ms a plan process has to reach planning, and planning never simulates. Third-party
# headers are SYSTEM so that their warnings do not fail the project's build.
add_library(safeplan_physics_bullet MODULE src/bullet_module.cpp)
target_include_directories(safeplan_physics_bullet SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(safeplan_physics_bullet PRIVATE ${BULLET_LIBRARIES} safeplan_warnings)
set_target_properties(safeplan_physics_bullet PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
target_link_options(safeplan_physics_bullet PRIVATE $<$<NOT:$<BOOL:${SAFEPLAN_FUZZ}>>:-Wl,--no-undefined>)
target_compile_definitions(safeplan_sim PRIVATE
  SAFEPLAN_PHYSICS_MODULE_PATH="$<TARGET_FILE:safeplan_physics_bullet>")
# Whatever links safeplan_sim can simulate, so the module is built with it.
add_dependencies(safeplan_sim safeplan_physics_bullet)
