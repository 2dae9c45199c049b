#pragma once
// Motion bounds of links along straight joint-space segments (paper Appendix A, Eq. 10).
#include <cmath>
#include <cstddef>
#include <vector>

#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/collision/sphere_cover.hpp"

namespace safeplan {

/// Appends, for every joint of `group` (group order), the coefficient R_j such that every
/// point of the spheres `spheres` (in the frame of link `link`) moves by at most
/// sum_j R_j |qb_j - qa_j| along the segment from qa to qb, and by at most t times that up
/// to q(t) = qa + t (qb - qa). A point is a sphere of radius 0. The derivation is in
/// motion_bound.cpp.
void appendMotionCoefficients(const RobotModel& model, const JointGroup& group, int link,
                              const std::vector<LocalSphere>& spheres, std::vector<double>& out);

/// Eq. 10's lambda from such coefficients (`dof` of them, group order): the bound
/// sum_j R_j |qb_j - qa_j| on how far the points move from qa to qb.
inline double motionBound(const double* coefficients, const double* qa, const double* qb, std::size_t dof) {
  double bound = 0.0;
  for (std::size_t j = 0; j < dof; ++j) bound += coefficients[j] * std::abs(qb[j] - qa[j]);
  return bound;
}

}  // namespace safeplan
