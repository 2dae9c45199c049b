#include "safeplan/kinematics.hpp"

#include <stdexcept>

namespace safeplan {

GroupKinematics::GroupKinematics(const RobotModel& model, const JointGroup& group, Eigen::VectorXd reference)
    : model_(model), group_(group), joint_values_(std::move(reference)) {
  const auto n = static_cast<Eigen::Index>(model.joints().size());
  if (joint_values_.size() == 0) joint_values_ = Eigen::VectorXd::Zero(n);
  if (joint_values_.size() != n) {
    throw std::invalid_argument("reference configuration has " + std::to_string(joint_values_.size()) +
                                " values, the robot has " + std::to_string(n) + " joints");
  }
  // Links that do not move with the group are computed once, here.
  model.computeLinkPoses(joint_values_, poses_);
}

void GroupKinematics::setConfiguration(const double* q) {
  const auto& joints = group_.modelJointIndices();
  // Callers often ask again for the configuration they set last (one state's pairs, one
  // segment end's self pairs): the poses are still those.
  bool same = valid_;
  for (std::size_t i = 0; same && i < joints.size(); ++i) same = joint_values_[joints[i]] == q[i];
  if (same) return;
  for (std::size_t i = 0; i < joints.size(); ++i) joint_values_[joints[i]] = q[i];
  valid_ = true;
  ++version_;
  const auto& links = model_.links();
  for (int li : group_.movingLinks()) {
    const Link& link = links[static_cast<std::size_t>(li)];
    const double value = link.joint >= 0 ? joint_values_[link.joint] : 0.0;
    poses_[static_cast<std::size_t>(li)] = poses_[static_cast<std::size_t>(link.parent)] * model_.parentTLink(li, value);
  }
}

}  // namespace safeplan
