#include "safeplan/model/joint_group.hpp"

#include <algorithm>
#include <stdexcept>

namespace safeplan {

JointGroup::JointGroup(const RobotModel& model, std::string base, std::vector<std::string> tips)
    : base_(std::move(base)), tips_(std::move(tips)) {
  if (tips_.empty()) throw std::invalid_argument("a joint group needs at least one tip link");
  const int base_index = model.linkIndex(base_);
  if (base_index < 0) throw std::invalid_argument("base link '" + base_ + "' is not in the robot");
  const auto& links = model.links();

  for (const std::string& tip : tips_) {
    const int tip_index = model.linkIndex(tip);
    if (tip_index < 0) throw std::invalid_argument("tip link '" + tip + "' is not in the robot");
    // Walk up from the tip to the base, collecting movable joints.
    std::vector<int> path;
    int link = tip_index;
    while (link != base_index) {
      if (link < 0) {
        throw std::invalid_argument("tip link '" + tip + "' is not a descendant of base link '" + base_ + "'");
      }
      if (links[static_cast<std::size_t>(link)].joint >= 0) path.push_back(links[static_cast<std::size_t>(link)].joint);
      link = links[static_cast<std::size_t>(link)].parent;
    }
    tip_links_.push_back(tip_index);
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      if (std::find(model_joints_.begin(), model_joints_.end(), *it) == model_joints_.end()) {
        model_joints_.push_back(*it);
      }
    }
  }

  const std::size_t n = model_joints_.size();
  lower_.resize(static_cast<Eigen::Index>(n));
  upper_.resize(static_cast<Eigen::Index>(n));
  velocity_.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const Joint& joint = model.joints()[static_cast<std::size_t>(model_joints_[i])];
    joint_names_.push_back(joint.name);
    lower_[static_cast<Eigen::Index>(i)] = joint.limits.lower;
    upper_[static_cast<Eigen::Index>(i)] = joint.limits.upper;
    velocity_[static_cast<Eigen::Index>(i)] = joint.limits.velocity;
  }

  // The group joint nearest above each link: its own joint if that is a group joint, else
  // its parent's; -1 (the link does not move with the group) when there is none. The
  // topological order lets one forward pass decide it.
  std::vector<bool> in_group(model.joints().size(), false);
  for (int j : model_joints_) in_group[static_cast<std::size_t>(j)] = true;
  nearest_joint_.assign(links.size(), -1);
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Link& l = links[i];
    if (l.joint >= 0 && in_group[static_cast<std::size_t>(l.joint)]) {
      nearest_joint_[i] = static_cast<int>(std::find(model_joints_.begin(), model_joints_.end(), l.joint) - model_joints_.begin());
    } else if (l.parent >= 0) {
      nearest_joint_[i] = nearest_joint_[static_cast<std::size_t>(l.parent)];
    }
    if (nearest_joint_[i] >= 0) moving_links_.push_back(static_cast<int>(i));
  }
}

bool JointGroup::jointMoves(std::size_t joint, int link, const RobotModel& model) const {
  const int model_joint = model_joints_[joint];
  for (int k = link; k >= 0; k = model.links()[static_cast<std::size_t>(k)].parent) {
    if (model.links()[static_cast<std::size_t>(k)].joint == model_joint) return true;
  }
  return false;
}

int JointGroup::indexOf(const std::string& joint_name) const {
  const auto it = std::find(joint_names_.begin(), joint_names_.end(), joint_name);
  return it == joint_names_.end() ? -1 : static_cast<int>(it - joint_names_.begin());
}

}  // namespace safeplan
