#pragma once
// The configuration space of a joint group as an OMPL state space: a real vector space with
// one dimension per group joint (group order, radians or metres), bounded by the joint
// position limits. Continuous joints are bounded to [-pi, pi] (they would need SO(2)
// dimensions to wrap; Baxter's arms have none).
#include <memory>

#include <Eigen/Core>
#include <ompl/base/State.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "safeplan/model/joint_group.hpp"

namespace safeplan::omplx {

/// A bounded real vector space named after the group's joints.
std::shared_ptr<ompl::base::RealVectorStateSpace> makeJointSpace(const JointGroup& group);

/// The values of a state of such a space (group order); no allocation.
inline const double* values(const ompl::base::State* s) {
  return s->as<ompl::base::RealVectorStateSpace::StateType>()->values;
}
inline double* values(ompl::base::State* s) { return s->as<ompl::base::RealVectorStateSpace::StateType>()->values; }

/// Copies between a state and an Eigen vector of the same dimension.
void copyToState(const Eigen::VectorXd& q, ompl::base::State* s);
Eigen::VectorXd toVector(const ompl::base::State* s, std::size_t dof);

}  // namespace safeplan::omplx
