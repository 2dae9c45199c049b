add_executable(safeplan safeplan_main.cpp)
target_link_libraries(safeplan PRIVATE safeplan_planner CLI11::CLI11 nlohmann_json::nlohmann_json safeplan_warnings)
