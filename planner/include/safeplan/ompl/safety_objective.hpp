#pragma once
// The bi-objective cost of the paper (§4) as an OMPL optimization objective.
//
// safeplan::BiRRTStar reads the bi-objective interface: Cost values with both objectives and
// both layers (Eq. 3, 4, 7), compared by >_g (Eq. 2). OMPL's generic code (and any OMPL
// planner given this objective) sees a scalar projection: the negated weighted clearance
// combined by its worst (max of the negations), i.e. "maximise the smallest weighted
// clearance along the path", with the motion cost from the continuous check (Algorithm 4)
// rather than from sampled states. The awareness objective has no scalar reading that
// composes, so only BiRRTStar optimises both.
#include <memory>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>

#include "safeplan/safety/safety_model.hpp"
#include "safeplan/base/workspace_pool.hpp"

namespace safeplan::omplx {

class SafetyObjective : public ompl::base::OptimizationObjective {
 public:
  SafetyObjective(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const SafetyModel> model);

  // --- the bi-objective interface (thread-safe given one workspace per thread) ---
  const SafetyModel& model() const { return *model_; }
  std::shared_ptr<const SafetyModel> modelPtr() const { return model_; }
  const CostWeights& weights() const { return model_->weights(); }
  std::unique_ptr<CostWorkspace> makeWorkspace() const { return model_->evaluator().makeWorkspace(); }
  /// Eq. 3 for a state on its own.
  safeplan::Cost stateCostOf(const double* q, CostWorkspace& ws) const { return model_->evaluator().stateCost(q, ws); }
  /// Eq. 4 for a straight segment, with its validity (obstacles, people, self-collision).
  SegmentCost segmentCostOf(const double* qa, const double* qb, CostWorkspace& ws) const {
    return model_->evaluator().segmentCost(qa, qb, ws);
  }
  /// segmentCostOf() in two halves (path_cost.hpp): validity and clearance, then awareness.
  SegmentCost segmentValidityOf(const double* qa, const double* qb, CostWorkspace& ws) const {
    return model_->evaluator().segmentValidity(qa, qb, ws);
  }
  /// Validity only, and the clearance alone (issue 15: the anytime phase checks first and
  /// scores later).
  bool segmentFreeOf(const double* qa, const double* qb, CostWorkspace& ws) const {
    return model_->evaluator().segmentFree(qa, qb, ws);
  }
  double segmentClearanceOf(const double* qa, const double* qb, CostWorkspace& ws) const {
    return model_->evaluator().segmentClearance(qa, qb, ws);
  }
  double segmentAwarenessOf(const double* qa, const double* qb, CostWorkspace& ws) const {
    return model_->evaluator().segmentAwareness(qa, qb, ws);
  }

  // --- OMPL's scalar interface (see above) ---
  ompl::base::Cost stateCost(const ompl::base::State* s) const override;
  ompl::base::Cost motionCost(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  ompl::base::Cost combineCosts(ompl::base::Cost c1, ompl::base::Cost c2) const override;
  ompl::base::Cost identityCost() const override;
  ompl::base::Cost infiniteCost() const override;

 private:
  std::shared_ptr<const SafetyModel> model_;
  mutable WorkspacePool<CostWorkspace> pool_;
};

}  // namespace safeplan::omplx
