add_library(safeplan_planner
  src/atomic_file.cpp
  src/awareness.cpp
  src/clearance.cpp
  src/configuration.cpp
  src/cost.cpp
  src/distance_engine.cpp
  src/error.cpp
  src/inverse_kinematics.cpp
  src/joint_group.cpp
  src/kinematics.cpp
  src/motion_bound.cpp
  src/path_cost.cpp
  src/obstacle.cpp
  src/robot_model.cpp
  src/safety_model.cpp
  src/scene.cpp
  src/self_collision.cpp
  src/shapes.cpp
  src/sphere_cover.cpp
  src/sphere_lanes_avx512.cpp
  src/sphere_lanes_portable.cpp
  src/yaml_reader.cpp
)
target_include_directories(safeplan_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(safeplan_planner
  PUBLIC Eigen3::Eigen
  PRIVATE safeplan_warnings fcl urdfdom::urdfdom_model yaml-cpp tinyxml console_bridge)
# errno is never read: let the compiler vectorize sqrt in the distance loops.
target_compile_options(safeplan_planner PRIVATE -fno-math-errno)
# The distance loops pass 32-byte vectors between internal inline functions; without AVX
# (SAFEPLAN_NATIVE=OFF) GCC warns that such an ABI would differ, which no caller can see.
target_compile_options(safeplan_planner PRIVATE -Wno-psabi)
# The obstacle-lane loops: multiply-adds fused (fewer roundings, and within the error bound
# of distance_engine.cpp either way), and one file built for AVX-512 with a run-time check.
set_source_files_properties(src/sphere_lanes_portable.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/sphere_lanes_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx512dq;-mfma;-ffp-contract=fast")
endif()

# The scenario reader sits above the planner and the human model (humans/ depends on the
# planner library), so it is a library of its own.
add_library(safeplan_scenario src/scenario.cpp)
target_link_libraries(safeplan_scenario
  PUBLIC safeplan_planner safeplan_humans
  PRIVATE safeplan_warnings yaml-cpp)

# Planning: the OMPL glue (joint space, validity checker, motion validator, objective), the
# paper's BiRRTStar planner, and planning a scenario with it or with OMPL's planners.
add_library(safeplan_planning
  src/ompl/birrt_instance.cpp
  src/ompl/birrt_star.cpp
  src/ompl/joint_space.cpp
  src/ompl/motion_validator.cpp
  src/ompl/safety_objective.cpp
  src/ompl/solution_board.cpp
  src/ompl/validity_checker.cpp
  src/planning.cpp)
target_include_directories(safeplan_planning SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(safeplan_planning
  PUBLIC safeplan_scenario ${OMPL_LIBRARIES} Threads::Threads
  PRIVATE safeplan_warnings)
