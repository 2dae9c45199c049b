#pragma once
// Everything that judges a configuration or a motion of one joint group, bundled: the
// distance engine (obstacles, people's parts, self-collision), the continuous clearance of
// segments (Algorithm 4), the awareness objective and the bi-objective cost (Eq. 3, 4, 7).
// Immutable once built and shared by threads; per-thread state lives in the workspaces each
// part makes.
#include <memory>
#include <string>
#include <vector>

#include "safeplan/safety/awareness.hpp"
#include "safeplan/safety/clearance.hpp"
#include "safeplan/safety/cost.hpp"
#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/safety/path_cost.hpp"
#include "safeplan/model/robot_model.hpp"

namespace safeplan {

struct SafetyModelOptions {
  DistanceEngineOptions distance;  ///< sphere tolerance, values of the joints outside the group
  ClearanceOptions clearance;      ///< epsilon of Algorithm 4, distance model
  AwarenessOptions awareness;      ///< threshold and resolution of §4.3
  CostWeights weights;             ///< alpha of Eq. 2, floors, layer-2 rule
};

class SafetyModel {
 public:
  /// `model` and `group` must outlive this. Obstacle poses and viewers in the root frame.
  /// Builds its own distance engine from options.distance.
  SafetyModel(const RobotModel& model, const JointGroup& group, std::vector<Obstacle> obstacles,
              const std::vector<SelfCollisionExemption>& exemptions, std::vector<Viewer> viewers,
              SafetyModelOptions options = {});
  /// With a distance engine built elsewhere (a scenario's, shared by everything that judges
  /// it); options.distance is replaced by the engine's own. Precondition: `engine` is not
  /// null, and nobody moves its obstacles (DistanceEngine::setObstaclePoses) while this
  /// model is in use.
  SafetyModel(std::shared_ptr<const DistanceEngine> engine, std::vector<Viewer> viewers, SafetyModelOptions options = {});

  const RobotModel& model() const { return engine_->model(); }
  const JointGroup& group() const { return engine_->group(); }
  const DistanceEngine& engine() const { return *engine_; }
  const std::shared_ptr<const DistanceEngine>& sharedEngine() const { return engine_; }
  const SegmentClearance& clearance() const { return clearance_; }
  const SegmentAwareness& awareness() const { return awareness_; }
  const CostEvaluator& evaluator() const { return evaluator_; }
  const CostWeights& weights() const { return options_.weights; }
  const SafetyModelOptions& options() const { return options_; }

  /// A configuration is valid when no link touches an obstacle (distance > 0 in the
  /// clearance's distance model, the conservative sphere model by default), no checked
  /// self pair is in contact, and every joint is within its limits.
  bool stateValid(const double* q, CostWorkspace& ws) const;

 private:
  SafetyModelOptions options_;
  std::shared_ptr<const DistanceEngine> engine_;
  SegmentClearance clearance_;
  SegmentAwareness awareness_;
  CostEvaluator evaluator_;
};

}  // namespace safeplan
