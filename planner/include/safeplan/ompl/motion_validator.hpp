#pragma once
// OMPL motion validity for a joint group: the bisection continuous collision check of
// Appendix A (Algorithm 4, SegmentClearance) against the obstacles and people, and the same
// bisection guarding the self-collision pairs. Unlike OMPL's discrete validator there is no
// resolution to choose: a motion called valid is proven free in the sphere model, which
// encloses the links.
#include <memory>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>

#include "safeplan/safety/safety_model.hpp"
#include "safeplan/base/workspace_pool.hpp"

namespace safeplan::omplx {

class ClearanceMotionValidator : public ompl::base::MotionValidator {
 public:
  ClearanceMotionValidator(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const SafetyModel> model);

  /// Both ends are assumed valid (OMPL's contract); the whole segment is checked anyway.
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  /// The same, and on failure the last valid state and its fraction of the way: the segment is
  /// checked in pieces of at most `piece` (joint-space length) from s1; the start of the
  /// first piece that fails is reported (so lastValid is proven reachable from s1).
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

  const SafetyModel& model() const { return *model_; }
  static constexpr double piece = 0.05;  ///< [rad] pieces of the lastValid search

 private:
  bool free(const double* qa, const double* qb) const;
  std::shared_ptr<const SafetyModel> model_;
  mutable WorkspacePool<ClearanceWorkspace> pool_;
};

}  // namespace safeplan::omplx
