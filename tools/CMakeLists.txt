# The command-line tool's subcommands, a library so that the fuzz target fuzz_cli (issue 13)
# parses through the same set-up as the tool.
add_library(safeplan_cli STATIC
  cli/awareness_grid.cpp
  cli/batch.cpp
  cli/clearance.cpp
  cli/command_line.cpp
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
target_include_directories(safeplan_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(safeplan_cli PUBLIC safeplan_ompl CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE safeplan_warnings)
# The physics harness's subcommands (simulate, render).
target_link_libraries(safeplan_cli PUBLIC safeplan_sim)
# Scenario batches (batch, batch merge, batch replay).
target_link_libraries(safeplan_cli PUBLIC safeplan_batch)
# Every subcommand includes CLI11 and nlohmann/json (common.hpp), which were most of each
# file's compile time (about 19 s each): compile them once.
target_precompile_headers(safeplan_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Geometry> <iostream>)
# The subcommands only parse options and print JSON (the work happens in the libraries), and
# compiling CLI11 and nlohmann/json at -O3 in each of them took most of the rest: -O1 here.
target_compile_options(safeplan_cli PRIVATE -O1)

add_executable(safeplan safeplan_main.cpp)
target_link_libraries(safeplan PRIVATE safeplan_cli safeplan_warnings)
target_precompile_headers(safeplan REUSE_FROM safeplan_cli)
target_compile_options(safeplan PRIVATE -O1)
