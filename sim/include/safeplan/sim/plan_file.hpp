#pragma once
// PLAN.json, the plan the planner writes and the simulation executes:
//   {"joint_names": ["right_s0", ...], "path": [[q0, q1, ...], ...], ...}
// Rows list the joints in the order of joint_names, radians. Other keys (what the planner
// records about the plan) are left alone. Every problem is an InputError naming the file
// and the field: malformed JSON, a missing key, an unknown or repeated joint, a group joint
// missing, a row of the wrong length, a value that is not a number or outside the limits.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safeplan/joint_group.hpp"

namespace safeplan::sim {

struct Plan {
  std::string source;                  ///< file path
  std::vector<Eigen::VectorXd> path;   ///< waypoints in the group's joint order [rad]
};

Plan readPlanFile(const std::string& path, const JointGroup& group);
/// The same from text; `source` names it in errors.
Plan parsePlan(const std::string& text, const std::string& source, const JointGroup& group);

}  // namespace safeplan::sim
