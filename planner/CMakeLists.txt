# The planner library, one folder per layer and one static library per folder, bottom-up:
#   base -> geometry -> model -> collision -> safety -> (humans/) -> scenario -> ompl
# A layer links (and its files include) only the layers below it; tools/check-layers checks
# the include lines and runs as a test. Public headers mirror the folders:
# planner/include/safeplan/<layer>/.

# safeplan_layer(NAME SOURCES...): the library safeplan_NAME from NAME/SOURCES, with the
# project's warnings and the public include root.
function(safeplan_layer name)
  list(TRANSFORM ARGN PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/${name}/")
  add_library(safeplan_${name} STATIC ${ARGN})
  target_include_directories(safeplan_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(safeplan_${name} PRIVATE safeplan_warnings)
  # errno is never read: let the compiler vectorize sqrt in the distance and cost loops.
  target_compile_options(safeplan_${name} PRIVATE -fno-math-errno)
endfunction()

# Errors, input files read whole, atomic output files and folders, output targets, the
# SIGINT/SIGTERM clean-up, child processes, UTF-8 validation, the strict YAML reader, workspace pools.
safeplan_layer(base atomic_file.cpp child_process.cpp error.cpp folder_output.cpp input_file.cpp
  interrupt_cleanup.cpp output_target.cpp stale_temporaries.cpp utf8.cpp yaml_reader.cpp)
target_link_libraries(safeplan_base PUBLIC yaml-cpp Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)

# Shapes (primitives and convex polytopes, read from STL meshes) and obstacles (pose in the
# robot's root frame, category, weighting factor).
safeplan_layer(geometry convex_polytope.cpp obstacle.cpp shapes.cpp stl_file.cpp)
target_link_libraries(safeplan_geometry PUBLIC safeplan_base PRIVATE Qhull::qhullstatic_r)

# The robot: URDF model (collision meshes as convex shapes), joint groups, forward and inverse kinematics, configurations,
# self-collision exemptions.
safeplan_layer(model blended_path.cpp configuration.cpp inverse_kinematics.cpp joint_group.cpp kinematics.cpp sin_cos.cpp
  mesh_shape.cpp robot_model.cpp self_collision.cpp)
target_link_libraries(safeplan_model PUBLIC safeplan_geometry
  PRIVATE urdfdom::urdfdom_model tinyxml console_bridge)

# Distances: the distance engine (exact with FCL, or sphere covers), motion bounds, and the
# single-precision obstacle-lane kernels in collision/lanes/.
safeplan_layer(collision distance_engine.cpp motion_bound.cpp pair_table.cpp sphere_cover.cpp sphere_tree.cpp
  lanes/sphere_lanes_avx512.cpp lanes/sphere_lanes_portable.cpp)
target_link_libraries(safeplan_collision PUBLIC safeplan_model PRIVATE fcl)
# The distance loops pass 32-byte vectors between internal inline functions; without AVX
# (SAFEPLAN_NATIVE=OFF) GCC warns that such an ABI would differ, which no caller can see.
target_compile_options(safeplan_collision PRIVATE -Wno-psabi)
# The obstacle-lane loops: multiply-adds fused (fewer roundings, and within the error bound
# of distance_engine.cpp either way), and one file built for AVX-512 with a run-time check.
set_source_files_properties(collision/lanes/sphere_lanes_portable.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(collision/lanes/sphere_lanes_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx512dq;-mfma;-ffp-contract=fast")
endif()

# The paper's objectives: segment clearance (Algorithm 4), awareness (§4.3), costs (Eq. 2-7),
# path costs, shortening that keeps the cost (issue 14), and the safety model that holds
# them together.
safeplan_layer(safety awareness.cpp blend_clearance.cpp clearance.cpp cost.cpp cost_profile.cpp path_cost.cpp path_shortening.cpp
  safety_model.cpp)
target_link_libraries(safeplan_safety PUBLIC safeplan_collision)

# Scene and scenario files (above humans/, whose people a scenario holds).
safeplan_layer(scenario moveit_import.cpp scenario.cpp scene.cpp)
target_link_libraries(safeplan_scenario PUBLIC safeplan_humans)

# Planning: the OMPL glue (joint space, validity checker, motion validator, objective), the
# paper's BiRRTStar planner, plan(): a scenario planned with it or with OMPL's planners, and
# PLAN.json's reader and writer.
safeplan_layer(ompl birrt_instance.cpp birrt_star.cpp joint_space.cpp motion_validator.cpp
  plan_file.cpp planning.cpp safety_objective.cpp solution_board.cpp validity_checker.cpp)
target_include_directories(safeplan_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(safeplan_ompl PUBLIC safeplan_scenario ${OMPL_LIBRARIES} Threads::Threads)
