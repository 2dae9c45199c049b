#include "safeplan/ompl/safety_objective.hpp"

#include <algorithm>
#include <limits>
#include <utility>

#include "safeplan/ompl/joint_space.hpp"

namespace safeplan::omplx {

SafetyObjective::SafetyObjective(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const SafetyModel> model)
    : ompl::base::OptimizationObjective(si), model_(std::move(model)),
      pool_([m = model_] { return m->evaluator().makeWorkspace(); }) {
  description_ = "safeplan bi-objective: weighted clearance and awareness deviation (scalar view: -weighted clearance, worst)";
}

ompl::base::Cost SafetyObjective::stateCost(const ompl::base::State* s) const {
  auto ws = pool_.lease();
  return ompl::base::Cost(-model_->evaluator().stateClearance(values(s), *ws));
}

ompl::base::Cost SafetyObjective::motionCost(const ompl::base::State* s1, const ompl::base::State* s2) const {
  auto ws = pool_.lease();
  const SegmentCost c = segmentCostOf(values(s1), values(s2), *ws);
  return c.valid ? ompl::base::Cost(-c.cost.clearance.layer1) : infiniteCost();
}

ompl::base::Cost SafetyObjective::combineCosts(ompl::base::Cost c1, ompl::base::Cost c2) const {
  return ompl::base::Cost(std::max(c1.value(), c2.value()));  // the worst (least clearance)
}

ompl::base::Cost SafetyObjective::identityCost() const {
  return ompl::base::Cost(-std::numeric_limits<double>::infinity());
}

ompl::base::Cost SafetyObjective::infiniteCost() const {
  return ompl::base::Cost(std::numeric_limits<double>::infinity());
}

}  // namespace safeplan::omplx
