#pragma once
// Obstacles around the robot and their safety categories (paper §4.2).
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "safeplan/geometry/shapes.hpp"

namespace safeplan {

/// Categories in increasing order of safety priority.
enum class ObstacleCategory { Object, HumanLimb, HumanTorso, HumanHead };

/// Name used in files ("object", "limb", "torso", "head").
const char* categoryName(ObstacleCategory category);
/// Parses a file name of a category; std::nullopt when unknown.
std::optional<ObstacleCategory> categoryFromName(const std::string& name);

/// Weighting factor wf of paper §4.2: object 1, limb 0.8, torso 0.6, head 0.5. A distance
/// multiplied by a smaller factor is perceived as closer, so the head is the most avoided.
double defaultWeight(ObstacleCategory category);

struct Obstacle {
  std::string name;
  ObstacleCategory category = ObstacleCategory::Object;
  double weight = 1.0;  ///< wf, in (0, 1]; defaultWeight(category) unless overridden
  Shape shape;
  Eigen::Isometry3d root_T_obstacle = Eigen::Isometry3d::Identity();  ///< in the robot root frame
};

}  // namespace safeplan
