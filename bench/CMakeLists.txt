# Google Benchmark programs (SAFEPLAN_BUILD_BENCHMARKS; the top level finds `benchmark`).
# Run them through tools/run-bench, which builds in Release and keeps the output under
# results/bench/.
add_executable(bench_distance bench_distance.cpp)
# bench_distance has its own main (a reporter that prints the ratio exact/spheres), so it
# links benchmark::benchmark rather than benchmark::benchmark_main.
target_link_libraries(bench_distance PRIVATE safeplan_scenario benchmark::benchmark safeplan_warnings)
target_compile_definitions(bench_distance PRIVATE SAFEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# bench_sim: the physics harness's real-time factor and rendering rate (issue 5); its own
# main prints the figures.
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE safeplan_sim benchmark::benchmark safeplan_warnings)
target_compile_definitions(bench_sim PRIVATE SAFEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# bench_planner: what one planner step costs (segment cost and its parts, state cost, the
# motion check of OMPL's planners) on the balloons scenario.
add_executable(bench_planner bench_planner.cpp quiet_main.cpp)
target_link_libraries(bench_planner PRIVATE safeplan_ompl benchmark::benchmark safeplan_warnings)
target_compile_definitions(bench_planner PRIVATE SAFEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# bench_batch: the batch's own overhead per run and as a share of its wall time (issue 11).
add_executable(bench_batch bench_batch.cpp)
target_link_libraries(bench_batch PRIVATE safeplan_batch SQLite::SQLite3 benchmark::benchmark_main safeplan_warnings)
target_compile_definitions(bench_batch PRIVATE SAFEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# bench_startup: the wall time of a whole `safeplan` process, spawned and waited for (issue
# 11): `plan` on balloons with one iteration, and `--help`.
add_executable(bench_startup bench_startup.cpp)
target_link_libraries(bench_startup PRIVATE benchmark::benchmark safeplan_warnings)
target_compile_definitions(bench_startup PRIVATE SAFEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SAFEPLAN_CLI="$<TARGET_FILE:safeplan>")
add_dependencies(bench_startup safeplan)
# bench_checking: checking at VAMP's pace (issue 15): a free state's self-collision and
# validity, and the time to a first solution, right arm and both arms on balloons.
add_executable(bench_checking bench_checking.cpp quiet_main.cpp)
target_link_libraries(bench_checking PRIVATE safeplan_ompl benchmark::benchmark safeplan_warnings)
target_compile_definitions(bench_checking PRIVATE SAFEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
