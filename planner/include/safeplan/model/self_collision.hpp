#pragma once
// Which link pairs are checked for self-collision. The exemptions of a robot stand in
// one readable YAML list beside its URDF ("<urdf stem>.self_collision.yaml"):
//   urdf: baxter.urdf
//   exempt:
//     - {links: [torso, right_upper_shoulder], reason: "..."}
// Every pair of links with collision geometry is checked unless listed. Without such a
// file, only links joined directly by a joint are exempt.
#include <string>
#include <utility>
#include <vector>

#include "safeplan/model/robot_model.hpp"
#include "safeplan/model/joint_group.hpp"

namespace safeplan {

struct SelfCollisionExemption {
  std::string link_a;
  std::string link_b;
  std::string reason;
};

/// Reads an exemption file. Throws InputError naming the file, line and field for
/// malformed YAML, unknown keys, or links that `model` does not have.
std::vector<SelfCollisionExemption> loadSelfCollisionExemptions(const std::string& path,
                                                                const RobotModel& model);

/// The default file path for a URDF path (same folder, ".self_collision.yaml" suffix).
std::string defaultExemptionPath(const std::string& urdf_path);

/// Exemptions used when no file exists: every pair joined by a joint.
std::vector<SelfCollisionExemption> adjacentLinkExemptions(const RobotModel& model);

/// The pairs (link index a < b) to check: both links have collision geometry, a group
/// joint moves one relative to the other (JointGroup::nearestJointAbove() differs), and the
/// pair is not exempt.
std::vector<std::pair<int, int>> selfCollisionPairs(
    const RobotModel& model, const JointGroup& group,
    const std::vector<SelfCollisionExemption>& exemptions);

}  // namespace safeplan
