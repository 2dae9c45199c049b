# Scenario batches (issue 11): batch files, per-run variations, runs in worker processes,
# results.db (SQLite, OMPL's benchmark schema) and results.log (OMPL's log format).
# The layer above sim/ and below the command line.
add_library(safeplan_batch STATIC
  src/batch_file.cpp
  src/batch_runner.cpp
  src/machine.cpp
  src/properties.cpp
  src/replay.cpp
  src/results_db.cpp
  src/results_log.cpp
  src/run.cpp
  src/variation.cpp
  src/workers.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/revision.cpp)
target_include_directories(safeplan_batch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(safeplan_batch PUBLIC safeplan_sim safeplan_ompl nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3 yaml-cpp safeplan_warnings)

# The revision results.db and the report name, refreshed at every build (revision.cmake).
add_custom_target(safeplan_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/revision.cpp
    -P ${CMAKE_CURRENT_SOURCE_DIR}/revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/revision.cpp)
add_dependencies(safeplan_batch safeplan_revision)
set_source_files_properties(src/machine.cpp PROPERTIES COMPILE_DEFINITIONS "SAFEPLAN_VERSION=\"${PROJECT_VERSION}\"")
