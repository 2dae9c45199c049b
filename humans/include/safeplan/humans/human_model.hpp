#pragma once
// One person as the planner sees them: body parts as obstacles (paper §4.2) and a head pose
// for the awareness objective (paper §4.3).
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/humans/human_parameters.hpp"
#include "safeplan/geometry/obstacle.hpp"

namespace safeplan::humans {

class HumanModel {
 public:
  /// A person given part by part (e.g. from a scene file or a tracker). `parts` are used as
  /// they are (names, categories and weights included); `root_T_head` places the head centre,
  /// and its +x axis is the gaze. All in `frame`. Throws std::invalid_argument for an empty
  /// name or frame, a part with an empty name or a weight outside (0, 1], or a head pose that
  /// is not finite or whose rotation is not a proper rotation.
  HumanModel(std::string name, std::vector<Obstacle> parts, const Eigen::Isometry3d& root_T_head,
             std::string frame = "base");

  const std::string& name() const { return name_; }
  /// The root frame every pose here is expressed in.
  const std::string& frame() const { return frame_; }
  const std::vector<Obstacle>& parts() const { return parts_; }
  const Eigen::Isometry3d& headPose() const { return root_T_head_; }
  /// Centre of the head, root frame [m]: the origin of the gaze.
  Eigen::Vector3d headCentre() const { return root_T_head_.translation(); }
  /// Unit vector, root frame: the head's +x axis.
  Eigen::Vector3d gazeDirection() const { return root_T_head_.linear().col(0); }

 private:
  std::string name_;
  std::string frame_;
  std::vector<Obstacle> parts_;
  Eigen::Isometry3d root_T_head_;
};

/// The parametric person: ten parts, each named "<name>/<part>" with the category's
/// defaultWeight():
///   head                                    sphere   HumanHead
///   torso                                   capsule  HumanTorso
///   left_upper_arm, right_upper_arm         capsule  HumanLimb  (shoulder to elbow)
///   left_lower_arm, right_lower_arm         capsule  HumanLimb  (elbow to fingertip, hand included)
///   left_upper_leg, right_upper_leg         capsule  HumanLimb  (hip to knee)
///   left_lower_leg, right_lower_leg         capsule  HumanLimb  (knee to ankle)
/// Sizes from anthropometry.hpp. The feet are not modelled: below the ankle they stay within
/// a few centimetres of the floor, which the robot must avoid anyway. Throws
/// std::invalid_argument for invalid parameters (see validate()).
HumanModel buildHuman(const HumanParameters& parameters);

}  // namespace safeplan::humans
