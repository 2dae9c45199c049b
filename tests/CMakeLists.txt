# The GoogleTest suite, one folder per layer (tests/<layer>/test_<unit>.cpp), each test
# linked against the layer it tests; helpers shared by several tests are in support/.
include(GoogleTest)

# safeplan_test(LAYER/NAME LIBRARIES...): the test program NAME from LAYER/NAME.cpp.
function(safeplan_test path)
  get_filename_component(name ${path} NAME)
  add_executable(${name} ${path}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE GTest::gtest_main safeplan_warnings ${ARGN})
  target_compile_definitions(${name} PRIVATE SAFEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 ${SAFEPLAN_TEST_PROPERTIES})
endfunction()
# A test of the command-line tool: it runs the built `safeplan` (and reads the scenarios
# with the library to know what to expect).
function(safeplan_cli_test path)
  safeplan_test(${path} safeplan_scenario nlohmann_json::nlohmann_json ${ARGN})
  get_filename_component(name ${path} NAME)
  target_compile_definitions(${name} PRIVATE SAFEPLAN_CLI="$<TARGET_FILE:safeplan>")
  add_dependencies(${name} safeplan)
endfunction()

safeplan_test(base/test_workspace_pool safeplan_base)  # no lock on the hot path (issue 15)

safeplan_test(model/test_fk_facts safeplan_model)
safeplan_test(model/test_sin_cos safeplan_model)  # the kinematics' sines and cosines (issue 15)
find_package(orocos_kdl REQUIRED)
safeplan_test(model/test_fk_kdl safeplan_model ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
target_include_directories(test_fk_kdl SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
safeplan_test(model/test_inverse_kinematics safeplan_model)
safeplan_test(model/test_meshes safeplan_model)  # STL files, convex hulls, URDF collision meshes (issue 12)

safeplan_test(collision/test_sphere_cover safeplan_collision)
safeplan_test(collision/test_distance safeplan_collision fcl)  # FCL: the mesh test's self-collision check
safeplan_test(collision/test_self_collision safeplan_collision fcl)
safeplan_test(collision/test_baxter_pieces safeplan_collision)

safeplan_test(safety/test_cost safeplan_safety)
safeplan_test(safety/test_clearance safeplan_safety)
safeplan_test(safety/test_awareness safeplan_safety)
safeplan_test(safety/test_path_cost safeplan_safety)
safeplan_test(safety/test_cost_profile safeplan_safety)
safeplan_test(safety/test_path_shortening safeplan_safety)  # issue 14
safeplan_test(safety/test_blend_clearance safeplan_safety)  # issue 14

safeplan_test(humans/test_human_model safeplan_humans)

safeplan_test(scenario/test_errors safeplan_scenario)
safeplan_test(scenario/test_scenario safeplan_scenario)

safeplan_test(ompl/test_planner safeplan_ompl fcl)
safeplan_test(ompl/test_planning_roots safeplan_ompl)
safeplan_test(ompl/test_planning_outcome safeplan_ompl)
safeplan_test(ompl/test_independent_check safeplan_ompl urdfdom::urdfdom_model)  # own kinematics and closed-form distances (issue 13)

safeplan_test(sim/test_time_parameterization safeplan_sim)
safeplan_test(sim/test_time_optimal_trajectory safeplan_sim)  # issue 14
safeplan_test(sim/test_sim_world safeplan_sim)

safeplan_cli_test(cli/test_cli)
safeplan_cli_test(cli/test_cli_plan)
safeplan_cli_test(cli/test_cli_import)  # MoveIt scenes and requests as scenarios (issue 12)
safeplan_cli_test(cli/test_cli_model_tools)  # hull, self-pairs, ik (issue 12)
safeplan_cli_test(cli/test_cli_hostile_input)  # what fuzzing found (issue 13): exit 2 and one line, never a crash or a hang
safeplan_cli_test(cli/test_cli_bad_input)  # bad meshes, scenes and requests through the tool: exit 2, one line, nothing written (issue 12)

# Tests that render with OSMesa (some of them through the simulation's frame recorder):
# LeakSanitizer is told to ignore what Mesa itself keeps
# allocated (support/lsan-mesa.supp says what); the suppression applies inside libOSMesa only.
set(SAFEPLAN_TEST_PROPERTIES
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/support/lsan-mesa.supp:print_suppressions=0")
safeplan_cli_test(cli/test_sim_cli)
safeplan_cli_test(cli/test_cli_outputs)  # outputs: only regular files, '-', checked first, full disks, signals (issue 13)
safeplan_test(sim/test_sim safeplan_sim)  # records frames too
safeplan_test(sim/test_commanded_trajectory safeplan_sim)  # blends checked by the planner's model (issue 14)
safeplan_test(sim/test_render safeplan_sim PNG::PNG)
safeplan_test(sim/test_sim_mesh safeplan_sim)  # convex shapes: physics and a frame
unset(SAFEPLAN_TEST_PROPERTIES)

# The layering itself: no include runs up a layer, no include cycle (tools/check-layers).
add_test(NAME Layers.IncludesRunDownwardOnly
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check-layers ${PROJECT_SOURCE_DIR})

# A plan process loads only what planning needs (issue 11's 30 ms start): no Bullet, no
# OSMesa in the executable, and plan runs with both modules unreachable.
add_test(NAME Startup.PlanProcessLoadsNoPhysicsNorRendering
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_plan_process_libraries.py
    --safeplan $<TARGET_FILE:safeplan> --scenario ${PROJECT_SOURCE_DIR}/scenarios/detour.yaml)  # solves in 200 iterations

# The batch layer (issue 11): batch files and variations, and the batch command end to end
# (results.db read with SQLite, results.log with OMPL's parser from ../shared/reference).
safeplan_test(batch/test_batch_file safeplan_batch)
set(SAFEPLAN_TEST_PROPERTIES
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/support/lsan-mesa.supp:print_suppressions=0")
safeplan_cli_test(batch/test_batch_cli SQLite::SQLite3)  # the smoke batch renders frames
unset(SAFEPLAN_TEST_PROPERTIES)

# tools/plot-batch on a smoke batch the test runs itself with the built safeplan (issue 11):
# the figures smoke.yaml's configurations allow are drawn and not blank, report.html is
# self-contained, report.md names every configuration, reruns are identical, bad input exits 2.
add_test(NAME Batch.PlotBatchSmoke
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/batch/test_plot_batch.py
    --safeplan $<TARGET_FILE:safeplan>
    --batch ${PROJECT_SOURCE_DIR}/scenarios/batches/smoke.yaml
    --plot-batch ${PROJECT_SOURCE_DIR}/tools/plot-batch
    --expect fig12,fig13,fig14,fig15,sim)
# The smoke batch renders frames: the Mesa LeakSanitizer suppression applies (ASan builds).
set_tests_properties(Batch.PlotBatchSmoke PROPERTIES TIMEOUT 900 LABELS batch
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/support/lsan-mesa.supp:print_suppressions=0")
