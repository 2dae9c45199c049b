#include "safeplan/model/inverse_kinematics.hpp"

#include <algorithm>
#include <random>
#include <vector>

namespace safeplan {
namespace {

// Twist error (position; rotation vector) taking the tip from its current pose to the goal.
Eigen::Matrix<double, 6, 1> twistError(const PoseGoal& goal, const Eigen::Isometry3d& tip) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = goal.root_T_tip.translation() - tip.translation();
  const Eigen::AngleAxisd r(goal.root_T_tip.linear() * tip.linear().transpose());
  e.tail<3>() = r.angle() * r.axis();
  return e;
}

// For each group joint, whether it moves `tip` (the joint's child is the tip or one of its
// ancestors). Computed once per search: the Jacobian's zero columns and the joints `hold` keeps.
std::vector<bool> jointsMovingTip(const GroupKinematics& fk, int tip) {
  std::vector<bool> moves(fk.group().dof(), false);
  for (std::size_t i = 0; i < moves.size(); ++i) moves[i] = fk.group().jointMoves(i, tip, fk.model());
  return moves;
}

// Geometric Jacobian of the tip's origin in the root frame, one column per group joint (zero
// for the joints that do not move it, `moves_tip`).
Eigen::MatrixXd jacobian(const GroupKinematics& fk, int tip, const std::vector<bool>& moves_tip) {
  const RobotModel& model = fk.model();
  const JointGroup& group = fk.group();
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(6, static_cast<Eigen::Index>(group.dof()));
  const Eigen::Vector3d p = fk.rootTLink(tip).translation();
  for (std::size_t i = 0; i < group.dof(); ++i) {
    if (!moves_tip[i]) continue;
    const Joint& joint = model.joints()[static_cast<std::size_t>(group.modelJointIndices()[i])];
    const Eigen::Isometry3d& child = fk.rootTLink(joint.child_link);
    const Eigen::Vector3d w = child.linear() * model.links()[static_cast<std::size_t>(joint.child_link)].axis;
    const auto col = static_cast<Eigen::Index>(i);
    if (joint.type == JointType::Prismatic) {
      j.block<3, 1>(0, col) = w;
    } else {
      j.block<3, 1>(0, col) = w.cross(p - child.translation());
      j.block<3, 1>(3, col) = w;
    }
  }
  return j;
}

bool meets(const PoseGoal& goal, const Eigen::Matrix<double, 6, 1>& e) {
  return e.head<3>().norm() <= goal.position_tolerance && e.tail<3>().norm() <= goal.orientation_tolerance;
}

}  // namespace

std::pair<double, double> poseError(const PoseGoal& goal, const double* q, GroupKinematics& fk) {
  fk.setConfiguration(q);
  const auto e = twistError(goal, fk.rootTLink(goal.tip_link));
  return {e.head<3>().norm(), e.tail<3>().norm()};
}

std::optional<Eigen::VectorXd> solveIk(const PoseGoal& goal, GroupKinematics& fk, const double* seed_q,
                                       const IkOptions& options) {
  const JointGroup& group = fk.group();
  const auto n = static_cast<Eigen::Index>(group.dof());
  const Eigen::VectorXd lo = group.lowerLimits(), hi = group.upperLimits();
  std::mt19937_64 rng(options.seed);
  const bool position_only = goal.orientation_tolerance >= 3.14159265358979;
  // The joints that move the tip: the others have zero Jacobian columns, so the search keeps
  // whatever value they start with.
  const std::vector<bool> moves_tip = jointsMovingTip(fk, goal.tip_link);
  Eigen::VectorXd q(n);
  for (int start = 0; start <= options.restarts; ++start) {
    if (start == 0 && seed_q) {
      q = Eigen::Map<const Eigen::VectorXd>(seed_q, n);
    } else {
      for (Eigen::Index i = 0; i < n; ++i) {
        // Continuous joints have infinite limits: start them within one turn.
        const double a = std::isfinite(lo[i]) ? lo[i] : -3.14159265358979, b = std::isfinite(hi[i]) ? hi[i] : 3.14159265358979;
        q[i] = std::uniform_real_distribution<double>(a, b)(rng);  // drawn for every joint: the same draws with or without `hold`
      }
    }
    if (options.hold) {
      for (Eigen::Index i = 0; i < n; ++i) {
        if (!moves_tip[static_cast<std::size_t>(i)]) q[i] = options.hold[i];
      }
    }
    for (int it = 0; it < options.iterations; ++it) {
      fk.setConfiguration(q.data());
      const auto e = twistError(goal, fk.rootTLink(goal.tip_link));
      if (meets(goal, e)) return q;
      Eigen::MatrixXd j = jacobian(fk, goal.tip_link, moves_tip);
      Eigen::Matrix<double, 6, 1> target = e;
      if (position_only) {  // any orientation will do: do not steer it
        j.bottomRows<3>().setZero();
        target.tail<3>().setZero();
      }
      const Eigen::Matrix<double, 6, 6> jjt =
          j * j.transpose() + options.damping * options.damping * Eigen::Matrix<double, 6, 6>::Identity();
      Eigen::VectorXd dq = j.transpose() * jjt.ldlt().solve(target);
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > options.max_step) dq *= options.max_step / largest;
      q = (q + dq).cwiseMax(lo).cwiseMin(hi);
    }
  }
  return std::nullopt;
}

}  // namespace safeplan
