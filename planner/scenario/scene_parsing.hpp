#pragma once
// Pieces of the scene file reader shared with the scenario reader (internal header).
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/geometry/obstacle.hpp"
#include "safeplan/scenario/scene.hpp"
#include "safeplan/base/yaml_reader.hpp"

namespace safeplan {

/// position: [x, y, z] with rpy: [r, p, y] (URDF convention) or quaternion: [x, y, z, w].
Eigen::Isometry3d readPose(const yaml::Field& item);
/// A strictly positive length [m].
double readPositive(const yaml::Field& f);
/// One obstacle entry (name, category, shape and its sizes, pose, weight).
Obstacle readObstacle(const yaml::Field& item);
/// A list of obstacles; names must differ from each other and from `known`.
std::vector<Obstacle> readObstacles(const yaml::Field& list, std::vector<Obstacle> known = {});
/// The robot entry {urdf, base, tips}; fills scene.urdf_path, robot, group and the
/// self-collision exemptions. scene.source must be set (URDF paths are relative to it).
void readRobot(const yaml::Field& robot, Scene& scene);

}  // namespace safeplan
