#pragma once
// Forward kinematics of a joint group: poses of every link in the URDF root frame.
// The joints outside the group stay at a reference configuration; the links they carry
// are computed once. setConfiguration() recomputes only the links that move with the
// group and never allocates (the hot path of distance and clearance queries).
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/robot_model.hpp"

namespace safeplan {

class GroupKinematics {
 public:
  /// `reference` holds a value for every RobotModel::joints() entry (the joints outside
  /// the group keep it); empty means all zero. The model and group must outlive this.
  GroupKinematics(const RobotModel& model, const JointGroup& group,
                  Eigen::VectorXd reference = Eigen::VectorXd());

  /// q has group.dof() entries, in group order. No allocation; nothing to compute when q is
  /// the configuration set last.
  void setConfiguration(const double* q);
  void setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q) { setConfiguration(q.data()); }

  /// Pose of link `link` in the root frame at the last configuration set.
  const Eigen::Isometry3d& rootTLink(int link) const { return poses_[static_cast<std::size_t>(link)]; }
  const std::vector<Eigen::Isometry3d>& rootTLinks() const { return poses_; }
  const RobotModel& model() const { return model_; }
  const JointGroup& group() const { return group_; }
  /// Changes whenever the poses change (never 0), for caches of values derived from them.
  std::uint64_t version() const { return version_; }

 private:
  const RobotModel& model_;
  const JointGroup& group_;
  Eigen::VectorXd joint_values_;            // all model joints
  std::vector<Eigen::Isometry3d> poses_;    // all links, root frame
  // The moving links in topological order; for a revolute joint about its frame's z axis
  // (every Baxter joint) and for a fixed one setConfiguration() composes the pose by hand.
  struct Step {
    enum Kind { ZRevolute, Fixed, Other };
    int link;
    Kind kind;
  };
  std::vector<Step> steps_;
  // The z-axis revolute steps' joint angles, in step order, and their sines and cosines
  // (sin_cos.hpp: all at once, before the poses are composed).
  std::vector<double> angle_, sin_, cos_;
  bool valid_ = false;                      // poses_ are those of the group values in joint_values_
  std::uint64_t version_ = 1;
};

}  // namespace safeplan
