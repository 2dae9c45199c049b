#include "safeplan/ompl/joint_space.hpp"

#include <cmath>
#include <numbers>

namespace safeplan::omplx {

std::shared_ptr<ompl::base::RealVectorStateSpace> makeJointSpace(const JointGroup& group) {
  const auto dof = static_cast<unsigned int>(group.dof());
  auto space = std::make_shared<ompl::base::RealVectorStateSpace>(dof);
  ompl::base::RealVectorBounds bounds(dof);
  for (unsigned int j = 0; j < dof; ++j) {
    const double lo = group.lowerLimits()[j], hi = group.upperLimits()[j];
    bounds.setLow(j, std::isfinite(lo) ? lo : -std::numbers::pi);
    bounds.setHigh(j, std::isfinite(hi) ? hi : std::numbers::pi);
    space->setDimensionName(j, group.jointNames()[j]);
  }
  space->setBounds(bounds);
  space->setName("joints");
  return space;
}

void copyToState(const Eigen::VectorXd& q, ompl::base::State* s) {
  double* v = values(s);
  for (Eigen::Index i = 0; i < q.size(); ++i) v[i] = q[i];
}

Eigen::VectorXd toVector(const ompl::base::State* s, std::size_t dof) {
  return Eigen::Map<const Eigen::VectorXd>(values(s), static_cast<Eigen::Index>(dof));
}

}  // namespace safeplan::omplx
