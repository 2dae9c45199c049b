#include "safeplan/model/kinematics.hpp"

#include <cmath>
#include <stdexcept>

#include "safeplan/model/sin_cos.hpp"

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
  for (int li : group.movingLinks()) {
    const Link& link = model.links()[static_cast<std::size_t>(li)];
    const bool revolute = link.joint_type == JointType::Revolute || link.joint_type == JointType::Continuous;
    const Step::Kind kind = revolute && link.axis == Eigen::Vector3d::UnitZ() ? Step::ZRevolute
                            : link.joint_type == JointType::Fixed               ? Step::Fixed
                                                                                : Step::Other;
    steps_.push_back({li, kind});
    if (kind == Step::ZRevolute) angle_.push_back(0.0);
  }
  sin_.resize(angle_.size());
  cos_.resize(angle_.size());
}

namespace {
// root_T_link = root_T_parent * parent_T_joint * Rz(q) (cq, sq: the cosine and sine of q), on the column-major 4x4 storage:
// A = R_parent R_joint, then Rz(q) mixes A's first two columns; t = R_parent t_joint + t_parent.
// The same as RobotModel::parentTLink()'s z-axis case followed by the product, without the
// temporary transform and the call for each link.
void composeZRevolute(const Eigen::Isometry3d& root_T_parent, const Eigen::Isometry3d& parent_T_joint, double cq,
                      double sq, Eigen::Isometry3d& root_T_link) {
  const double* p = root_T_parent.matrix().data();
  const double* j = parent_T_joint.matrix().data();
  double* out = root_T_link.matrix().data();
  double a[9];  // column-major 3x3
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) a[3 * c + r] = p[r] * j[4 * c] + p[4 + r] * j[4 * c + 1] + p[8 + r] * j[4 * c + 2];
  }
  for (int r = 0; r < 3; ++r) {
    out[r] = cq * a[r] + sq * a[3 + r];
    out[4 + r] = cq * a[3 + r] - sq * a[r];
    out[8 + r] = a[6 + r];
    out[12 + r] = p[r] * j[12] + p[4 + r] * j[13] + p[8 + r] * j[14] + p[12 + r];
  }
  out[3] = out[7] = out[11] = 0.0;
  out[15] = 1.0;
}

// root_T_link = root_T_parent * parent_T_joint for a link on a fixed joint (a gripper's
// parts, a cover hung on a link), the same rigid product on the 3x4 part only, instead of
// Eigen's product of two isometries on RobotModel::parentTLink()'s copy: the free-state self
// check against e1302e0 went from 0.94 to 0.75 (right arm) and 0.74 to 0.71 (both arms) when
// this was added to the pair tables' build (tools/compare-bench, 3 rounds each).
void composeFixed(const Eigen::Isometry3d& root_T_parent, const Eigen::Isometry3d& parent_T_joint,
                  Eigen::Isometry3d& root_T_link) {
  const double* p = root_T_parent.matrix().data();
  const double* j = parent_T_joint.matrix().data();
  double* out = root_T_link.matrix().data();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 3; ++r) out[4 * c + r] = p[r] * j[4 * c] + p[4 + r] * j[4 * c + 1] + p[8 + r] * j[4 * c + 2];
  }
  for (int r = 0; r < 3; ++r) out[12 + r] += p[12 + r];
  out[3] = out[7] = out[11] = 0.0;
  out[15] = 1.0;
}
}  // namespace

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
  std::size_t trig = 0;
  for (const Step& step : steps_) {
    if (step.kind != Step::ZRevolute) continue;
    const Link& link = links[static_cast<std::size_t>(step.link)];
    angle_[trig++] = link.joint >= 0 ? joint_values_[link.joint] : 0.0;
  }
  sinCos(angle_.data(), angle_.size(), sin_.data(), cos_.data());
  trig = 0;
  for (const Step& step : steps_) {
    const auto li = static_cast<std::size_t>(step.link);
    const Link& link = links[li];
    const Eigen::Isometry3d& root_T_parent = poses_[static_cast<std::size_t>(link.parent)];
    switch (step.kind) {
      case Step::ZRevolute:
        composeZRevolute(root_T_parent, link.parent_T_joint, cos_[trig], sin_[trig], poses_[li]);
        ++trig;
        break;
      case Step::Fixed: composeFixed(root_T_parent, link.parent_T_joint, poses_[li]); break;
      case Step::Other:
        poses_[li] = root_T_parent * model_.parentTLink(step.link, link.joint >= 0 ? joint_values_[link.joint] : 0.0);
        break;
    }
  }
}

}  // namespace safeplan
