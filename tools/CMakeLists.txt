add_executable(safeplan
  safeplan_main.cpp
  cli/awareness_grid.cpp
  cli/clearance.cpp
  cli/common.cpp
  cli/cost.cpp
  cli/distance.cpp
  cli/fk.cpp
  cli/plan.cpp
  cli/render.cpp
  cli/simulate.cpp)
target_include_directories(safeplan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(safeplan PRIVATE safeplan_planning safeplan_scenario CLI11::CLI11 nlohmann_json::nlohmann_json safeplan_warnings)
# The physics harness's subcommands (simulate, render).
target_link_libraries(safeplan PRIVATE safeplan_sim)
