# The human model: body parts as obstacles, gaze, keyframe timelines, awareness (issue 3).
add_library(safeplan_humans STATIC
  src/awareness.cpp
  src/build_human.cpp
  src/human_model.cpp
  src/human_parameters.cpp
  src/skeleton.cpp
  src/timeline.cpp
)
target_include_directories(safeplan_humans PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(safeplan_humans
  PUBLIC safeplan_safety
  PRIVATE safeplan_warnings)
