add_executable(safeplan
  safeplan_main.cpp
  cli/awareness_grid.cpp
  cli/batch.cpp
  cli/clearance.cpp
  cli/cost.cpp
  cli/distance.cpp
  cli/fk.cpp
  cli/hull.cpp
  cli/ik.cpp
  cli/import.cpp
  cli/plan.cpp
  cli/render.cpp
  cli/self_pairs.cpp
  cli/simulate.cpp)
target_include_directories(safeplan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(safeplan PRIVATE safeplan_ompl CLI11::CLI11 nlohmann_json::nlohmann_json safeplan_warnings)
# The physics harness's subcommands (simulate, render).
target_link_libraries(safeplan PRIVATE safeplan_sim)
# Scenario batches (batch, batch merge, batch replay).
target_link_libraries(safeplan PRIVATE safeplan_batch)
# Every subcommand includes CLI11 and nlohmann/json (common.hpp), which were most of each
# file's compile time (about 19 s each): compile them once.
target_precompile_headers(safeplan PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Geometry> <iostream>)
# The subcommands only parse options and print JSON (the work happens in the libraries), and
# compiling CLI11 and nlohmann/json at -O3 in each of them took most of the rest: -O1 here.
target_compile_options(safeplan PRIVATE -O1)
