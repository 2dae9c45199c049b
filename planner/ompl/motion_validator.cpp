#include "safeplan/ompl/motion_validator.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "safeplan/ompl/joint_space.hpp"

namespace safeplan::omplx {

ClearanceMotionValidator::ClearanceMotionValidator(const ompl::base::SpaceInformationPtr& si,
                                                   std::shared_ptr<const SafetyModel> model)
    : ompl::base::MotionValidator(si), model_(std::move(model)),
      pool_([m = model_] { return m->clearance().makeWorkspace(); }) {}

bool ClearanceMotionValidator::free(const double* qa, const double* qb) const {
  auto ws = pool_.lease();
  const SegmentClearance& c = model_->clearance();
  return c.obstacleFree(qa, qb, *ws) && c.selfCollisionFree(qa, qb, *ws);
}

bool ClearanceMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const {
  const bool ok = free(values(s1), values(s2));
  if (ok) ++valid_; else ++invalid_;
  return ok;
}

bool ClearanceMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                           std::pair<ompl::base::State*, double>& last_valid) const {
  const std::size_t dof = model_->group().dof();
  const double* a = values(s1);
  const double* b = values(s2);
  const double length = si_->distance(s1, s2);
  const int pieces = std::max(1, static_cast<int>(std::ceil(length / piece)));
  std::vector<double> from(a, a + dof), to(dof);
  for (int k = 1; k <= pieces; ++k) {
    const double t = static_cast<double>(k) / pieces;
    for (std::size_t j = 0; j < dof; ++j) to[j] = a[j] + t * (b[j] - a[j]);
    if (!free(from.data(), to.data())) {
      const double t_valid = static_cast<double>(k - 1) / pieces;
      if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, t_valid, last_valid.first);
      last_valid.second = t_valid;
      ++invalid_;
      return false;
    }
    from = to;
  }
  ++valid_;
  return true;
}

}  // namespace safeplan::omplx
