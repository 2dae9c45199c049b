#include "safeplan/collision/motion_bound.hpp"

#include <algorithm>
#include <cmath>

namespace safeplan {

// Motion bound of a link along a linear joint-space segment (Appendix A, Eq. 10): for every
// point p of the link's spheres, |p(t) - p(0)| <= t * lambda with
//   lambda = sum_j R_j |qb_j - qa_j|,
// because along q(t) = qa + t (qb - qa) the velocity of p is sum_j (dq_j/dt) w_j x (p - o_j)
// for revolute joints (w_j unit axis through o_j) and sum_j (dq_j/dt) a_j for prismatic
// ones, and |w_j x (p - o_j)| is p's distance to the axis of j. R_j bounds that distance
// over all configurations:
//  - j moves the link itself: the axis is fixed in the link frame, so R_j is exactly the
//    largest distance of the link's spheres from it, max_i (|c_i - (c_i.a) a| + r_i);
//  - j is further up the chain: |p - o_j| <= (sum of the origin offsets of the links from
//    j's child down to this link, plus the travel of prismatic joints among them)
//    + max_i (|c_i| + r_i), by the triangle inequality; rotations leave offsets' lengths;
//  - prismatic j: R_j = 1 (every point moves by the joint's displacement);
//  - j does not move the link: R_j = 0.
// The spheres enclose the link's primitives, so the bound holds for the exact model too.
void appendMotionCoefficients(const RobotModel& model, const JointGroup& group, int link,
                              const std::vector<LocalSphere>& spheres, std::vector<double>& out) {
  const auto& links = model.links();
  double extent = 0.0;
  for (const LocalSphere& s : spheres) extent = std::max(extent, s.center.norm() + s.radius);
  for (int mj : group.modelJointIndices()) {
    const Joint& joint = model.joints()[static_cast<std::size_t>(mj)];
    const bool prismatic = joint.type == JointType::Prismatic;
    // Walk up from the link to the joint's child, adding the offsets on the way.
    double chain = 0.0;
    int k = link;
    while (k >= 0 && k != joint.child_link) {
      const Link& l = links[static_cast<std::size_t>(k)];
      chain += l.parent_T_joint.translation().norm();
      if (l.joint_type == JointType::Prismatic) {
        const JointLimits& lim = model.joints()[static_cast<std::size_t>(l.joint)].limits;
        chain += std::max(std::abs(lim.lower), std::abs(lim.upper));
      }
      k = l.parent;
    }
    double coefficient = 0.0;
    if (k < 0) {
      coefficient = 0.0;  // the joint is not above this link
    } else if (prismatic) {
      coefficient = 1.0;
    } else if (k == link) {
      const Eigen::Vector3d a = links[static_cast<std::size_t>(link)].axis;
      for (const LocalSphere& s : spheres) {
        coefficient = std::max(coefficient, (s.center - s.center.dot(a) * a).norm() + s.radius);
      }
    } else {
      coefficient = chain + extent;
    }
    out.push_back(coefficient);
  }
}

JointTree makeJointTree(const RobotModel& model, const JointGroup& group) {
  JointTree tree;
  const std::size_t dof = group.dof();
  tree.begin.push_back(0);
  for (std::size_t j = 0; j < dof; ++j) {
    for (std::size_t k = 0; k < dof; ++k) {
      const int child = model.joints()[static_cast<std::size_t>(group.modelJointIndices()[k])].child_link;
      if (k != j && group.jointMoves(j, child, model)) tree.distal.push_back(static_cast<std::uint32_t>(k));
    }
    tree.begin.push_back(static_cast<std::uint32_t>(tree.distal.size()));
  }
  return tree;
}

void jointAxes(const GroupKinematics& fk, JointAxis* axes) {
  const RobotModel& model = fk.model();
  const auto& joints = fk.group().modelJointIndices();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = model.joints()[static_cast<std::size_t>(joints[j])];
    const Eigen::Isometry3d& root_T_child = fk.rootTLink(joint.child_link);
    axes[j].direction = root_T_child.linear() * model.links()[static_cast<std::size_t>(joint.child_link)].axis;
    axes[j].origin = root_T_child.translation();
    axes[j].prismatic = joint.type == JointType::Prismatic;
  }
}

}  // namespace safeplan
