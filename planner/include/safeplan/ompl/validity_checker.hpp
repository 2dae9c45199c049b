#pragma once
// OMPL state validity for a joint group: SafetyModel::stateValid() (joint limits, no
// link-obstacle contact in the conservative sphere model, no self-contact). clearance() is
// the smallest *weighted* distance wf * d over the link-obstacle pairs (paper §4.2), so that
// OMPL's MaximizeMinClearanceObjective optimises the same body-part priorities as the
// bi-objective cost's clearance.
#include <memory>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>

#include "safeplan/safety/safety_model.hpp"
#include "safeplan/base/workspace_pool.hpp"

namespace safeplan::omplx {

class SafetyValidityChecker : public ompl::base::StateValidityChecker {
 public:
  SafetyValidityChecker(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const SafetyModel> model);

  bool isValid(const ompl::base::State* state) const override;
  /// Weighted clearance [m] (Eq. 3's first row); <= 0 in contact, +inf without obstacles.
  double clearance(const ompl::base::State* state) const override;

  const SafetyModel& model() const { return *model_; }

 private:
  std::shared_ptr<const SafetyModel> model_;
  mutable WorkspacePool<CostWorkspace> pool_;
};

}  // namespace safeplan::omplx
