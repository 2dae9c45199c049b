#pragma once
// Inverse kinematics of a joint group's tip: damped least squares with random restarts.
// Used to turn an end-effector goal pose into goal configurations (paper §5: goal trees
// rooted at different IK solutions) and to tell that a goal pose is out of reach.
#include <cstdint>
#include <optional>

#include <Eigen/Geometry>

#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/model/robot_model.hpp"

namespace safeplan {

struct PoseGoal {
  int tip_link = -1;                                        ///< RobotModel link index
  Eigen::Isometry3d root_T_tip = Eigen::Isometry3d::Identity();  ///< wanted tip pose, root frame
  double position_tolerance = 0.005;                        ///< [m]
  double orientation_tolerance = 0.05;                      ///< [rad], angle of the rotation error; >= pi: any orientation
};

struct IkOptions {
  int restarts = 50;          ///< random starts after the seed
  int iterations = 200;       ///< damped least-squares steps per start
  double damping = 0.05;      ///< lambda of (J J^T + lambda^2 I)
  double max_step = 0.2;      ///< [rad] largest joint change per step
  std::uint64_t seed = 1;     ///< for the random starts
  /// A group configuration (group.dof() values) whose values the joints that do not move the
  /// goal's tip keep at every start, random ones included: with several tips (both arms),
  /// the other arm stays where `hold` has it. Null: those joints start like the others (the
  /// seed, then random), and the search never moves them. A group of one tip has no such joint.
  const double* hold = nullptr;
};

/// Position error [m] and rotation angle [rad] between the tip's pose at q and the goal.
std::pair<double, double> poseError(const PoseGoal& goal, const double* q, GroupKinematics& fk);

/// A configuration within the group's limits whose tip meets the goal's tolerances, searched
/// from `seed_q` (may be null) and then from random starts; std::nullopt when none is found.
/// Deterministic for a given options.seed.
std::optional<Eigen::VectorXd> solveIk(const PoseGoal& goal, GroupKinematics& fk, const double* seed_q,
                                       const IkOptions& options = {});

}  // namespace safeplan
