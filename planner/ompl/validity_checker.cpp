#include "safeplan/ompl/validity_checker.hpp"

#include <utility>

#include "safeplan/ompl/joint_space.hpp"

namespace safeplan::omplx {

SafetyValidityChecker::SafetyValidityChecker(const ompl::base::SpaceInformationPtr& si,
                                             std::shared_ptr<const SafetyModel> model)
    : ompl::base::StateValidityChecker(si), model_(std::move(model)),
      pool_([m = model_] { return m->evaluator().makeWorkspace(); }) {
  specs_.clearanceComputationType = ompl::base::StateValidityCheckerSpecs::EXACT;
}

bool SafetyValidityChecker::isValid(const ompl::base::State* state) const {
  auto ws = pool_.lease();
  return model_->stateValid(values(state), *ws);
}

double SafetyValidityChecker::clearance(const ompl::base::State* state) const {
  auto ws = pool_.lease();
  return model_->evaluator().stateClearance(values(state), *ws);
}

}  // namespace safeplan::omplx
