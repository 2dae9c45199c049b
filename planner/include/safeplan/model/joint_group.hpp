#pragma once
// A joint group: the movable joints on the paths from a base link to one or more tip
// links (e.g. Baxter's right arm: base -> right_gripper; both arms: two tips).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safeplan/model/robot_model.hpp"

namespace safeplan {

class JointGroup {
 public:
  /// Preconditions: `base` and every tip name links of `model`, each tip a descendant of
  /// `base`, at least one tip. Throws std::invalid_argument naming the offending link.
  JointGroup(const RobotModel& model, std::string base, std::vector<std::string> tips);

  const std::string& baseLink() const { return base_; }
  const std::vector<std::string>& tipLinks() const { return tips_; }
  const std::vector<int>& tipLinkIndices() const { return tip_links_; }
  std::size_t dof() const { return model_joints_.size(); }
  /// Joint names in group order (path order, first tip first, no duplicates).
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  /// Index of group joint i in RobotModel::joints().
  const std::vector<int>& modelJointIndices() const { return model_joints_; }
  const Eigen::VectorXd& lowerLimits() const { return lower_; }
  const Eigen::VectorXd& upperLimits() const { return upper_; }
  const Eigen::VectorXd& velocityLimits() const { return velocity_; }
  /// Links whose pose depends on a group joint, in topological order.
  const std::vector<int>& movingLinks() const { return moving_links_; }
  /// True when link `link` moves with the group.
  bool moves(int link) const { return nearestJointAbove(link) >= 0; }
  /// Group index of the group joint nearest above link `link` (its own joint or an
  /// ancestor's), -1 when no group joint moves it. Two links with the same one keep their
  /// relative pose whatever the group's configuration.
  int nearestJointAbove(int link) const { return nearest_joint_[static_cast<std::size_t>(link)]; }
  /// True when group joint `joint` (group index) is on the path from the root to `link` of
  /// `model` (the model this group was made from).
  bool jointMoves(std::size_t joint, int link, const RobotModel& model) const;
  /// Group index of a joint name, -1 when not in the group.
  int indexOf(const std::string& joint_name) const;

 private:
  std::string base_;
  std::vector<std::string> tips_;
  std::vector<int> tip_links_;
  std::vector<std::string> joint_names_;
  std::vector<int> model_joints_;
  Eigen::VectorXd lower_, upper_, velocity_;
  std::vector<int> moving_links_;
  std::vector<int> nearest_joint_;
};

}  // namespace safeplan
