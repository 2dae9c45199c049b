# The physics harness (issue 5): time parameterization, the Bullet world, measurement,
# SIM.json, the OSMesa renderer, frames and stills. PLAN.json is read by safeplan_ompl.
add_library(safeplan_sim STATIC
  src/frame_recorder.cpp
  src/measurement.cpp
  src/physics_world.cpp
  src/png_writer.cpp
  src/renderer.cpp
  src/sim_report.cpp
  src/simulation.cpp
  src/still_frame.cpp
  src/time_parameterization.cpp
)
target_include_directories(safeplan_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(safeplan_sim
  PUBLIC safeplan_ompl nlohmann_json::nlohmann_json
  PRIVATE safeplan_warnings nlohmann_json::nlohmann_json)
# Third-party headers are SYSTEM so that their warnings do not fail the project's build.
target_include_directories(safeplan_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(safeplan_sim PRIVATE ${BULLET_LIBRARIES})
# Off-screen rendering: OSMesa only (never libGL before it, see the Debian stack notes), GLU, libpng.
target_link_libraries(safeplan_sim PRIVATE PkgConfig::OSMESA PkgConfig::GLU PNG::PNG)
