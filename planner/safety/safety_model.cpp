#include "safeplan/safety/safety_model.hpp"

#include <memory>
#include <stdexcept>
#include <utility>

namespace safeplan {

SafetyModel::SafetyModel(const RobotModel& model, const JointGroup& group, std::vector<Obstacle> obstacles,
                         const std::vector<SelfCollisionExemption>& exemptions, std::vector<Viewer> viewers,
                         SafetyModelOptions options)
    : SafetyModel(std::make_shared<const DistanceEngine>(model, group, std::move(obstacles), exemptions, options.distance),
                  std::move(viewers), options) {}

namespace {
const DistanceEngine& checked(const std::shared_ptr<const DistanceEngine>& engine) {
  if (!engine) throw std::invalid_argument("SafetyModel: no distance engine");
  return *engine;
}
}  // namespace

SafetyModel::SafetyModel(std::shared_ptr<const DistanceEngine> engine, std::vector<Viewer> viewers, SafetyModelOptions options)
    : options_(std::move(options)),
      engine_(std::move(engine)),
      clearance_(checked(engine_), options_.clearance),
      awareness_(engine_->model(), engine_->group(), std::move(viewers), options_.awareness),
      evaluator_(clearance_, awareness_) {
  options_.distance = engine_->options();
}

bool SafetyModel::stateValid(const double* q, CostWorkspace& ws) const { return evaluator_.stateValid(q, ws); }

}  // namespace safeplan
