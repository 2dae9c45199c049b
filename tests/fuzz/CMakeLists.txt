# libFuzzer targets (issue 13): one per input reader, built with clang under ASan + UBSan
# (SAFEPLAN_FUZZ, the top-level CMakeLists.txt). tools/run-fuzz builds and runs them, each
# from a seed corpus of the shipped files plus tests/fuzz/corpus/<target>/ (inputs that once
# failed, kept as regression tests) with the formats' dictionary in tests/fuzz/dict/.
function(safeplan_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_definitions(${name} PRIVATE SAFEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

safeplan_fuzz_target(fuzz_urdf safeplan_model)
safeplan_fuzz_target(fuzz_scenario safeplan_scenario)
safeplan_fuzz_target(fuzz_plan safeplan_ompl)
safeplan_fuzz_target(fuzz_batch safeplan_batch)
safeplan_fuzz_target(fuzz_moveit safeplan_scenario)
safeplan_fuzz_target(fuzz_cli safeplan_cli)
safeplan_fuzz_target(fuzz_trajectory safeplan_sim)  # not a reader: the blends and the trajectory (issue 14)
