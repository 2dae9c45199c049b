#pragma once
// The scene file (YAML): a robot, its joint group and the obstacles around it, all in the
// robot's root frame, in metres and radians.
//
//   robot: {urdf: PATH relative to this file, base: LINK, tips: [LINK, ...]}
//   obstacles:
//     - {name: table, category: object, shape: box, size: [x, y, z],
//        position: [x, y, z], rpy: [r, p, y]}            # or quaternion: [x, y, z, w]
//     - {name: head, category: head, shape: sphere, radius: 0.1, position: [...], weight: 0.5}
//     - {name: rod, category: object, shape: cylinder, radius: 0.01, length: 1.0, position: [...]}
//     - {name: arm, category: limb, shape: capsule, radius: 0.05, length: 0.3, position: [...]}
//
// `category` is object|limb|torso|head; `weight` defaults to the category's factor
// (paper §4.2). Cylinder and capsule lengths run along the local z axis.
#include <memory>
#include <string>
#include <vector>

#include "safeplan/model/joint_group.hpp"
#include "safeplan/geometry/obstacle.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/model/self_collision.hpp"

namespace safeplan {

struct Scene {
  std::string source;      ///< path of the scene file
  std::string urdf_path;   ///< resolved path of the URDF
  std::shared_ptr<const RobotModel> robot;
  std::shared_ptr<const JointGroup> group;
  std::vector<Obstacle> obstacles;
  std::vector<SelfCollisionExemption> self_collision_exemptions;
};

/// Loads and validates a scene file. Throws InputError naming the file, the line and the
/// field for malformed YAML, unknown keys, wrong types, missing fields and bad values.
Scene loadScene(const std::string& path);

}  // namespace safeplan
