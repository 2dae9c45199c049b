#include "safeplan/safety/safety_model.hpp"

#include <utility>

namespace safeplan {

SafetyModel::SafetyModel(const RobotModel& model, const JointGroup& group, std::vector<Obstacle> obstacles,
                         const std::vector<SelfCollisionExemption>& exemptions, std::vector<Viewer> viewers,
                         SafetyModelOptions options)
    : options_(std::move(options)),
      engine_(model, group, std::move(obstacles), exemptions, options_.distance),
      clearance_(engine_, options_.clearance),
      awareness_(model, group, std::move(viewers), options_.awareness),
      evaluator_(clearance_, awareness_) {}

bool SafetyModel::stateValid(const double* q, CostWorkspace& ws) const { return evaluator_.stateValid(q, ws); }

}  // namespace safeplan
