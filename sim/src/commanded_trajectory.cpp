#include "safeplan/sim/commanded_trajectory.hpp"

#include <cmath>
#include <stdexcept>

#include "safeplan/base/error.hpp"
#include "safeplan/model/blended_path.hpp"
#include "safeplan/ompl/planning.hpp"
#include "safeplan/safety/blend_clearance.hpp"
#include "safeplan/sim/time_optimal_trajectory.hpp"

namespace safeplan::sim {

const char* trajectoryKindName(TrajectoryKind kind) {
  return kind == TrajectoryKind::RestToRest ? "rest-to-rest" : "time-optimal";
}

TrajectoryKind parseTrajectoryKind(const std::string& name, const std::string& field) {
  if (name == "time-optimal") return TrajectoryKind::TimeOptimal;
  if (name == "rest-to-rest") return TrajectoryKind::RestToRest;
  throw SettingError(field, "expected time-optimal or rest-to-rest, not '" + name + "'");
}

CommandedTrajectory commandedTrajectory(const Scenario& scenario, const std::vector<Eigen::VectorXd>& path,
                                        const TrajectoryLimits& limits, const TrajectoryOptions& options) {
  if (!(options.max_deviation >= 0.0) || !std::isfinite(options.max_deviation)) {
    throw std::invalid_argument("max_deviation: expected a finite deviation >= 0 [rad]");
  }
  if (!(options.blend_margin >= 0.0) || !std::isfinite(options.blend_margin)) {
    throw std::invalid_argument("blend_margin: expected a finite margin >= 0 [m]");
  }
  CommandedTrajectory out;
  std::vector<double> deviations(path.size(), 0.0);
  if (path.size() >= 2) {
    // The planner's model, as plan() makes it: the scenario's engine and weights.
    const auto model = makeSafetyModel(scenario, scenario.planner.alpha_clearance, scenario.planner.alpha_awareness);
    out.model = model;
    const auto ws = model->evaluator().makeWorkspace();
    const PathCost cost = model->evaluator().pathCost(path, *ws);
    if (cost.valid) {
      out.plan_clearance = cost.total.clearance.layer1;
      out.curve_clearance = out.plan_clearance;
      if (options.kind == TrajectoryKind::TimeOptimal && path.size() >= 3 && options.max_deviation > 0.0) {
        const BlendLimits blends =
            limitBlends(path, cost, options.max_deviation, options.blend_margin, model->evaluator(), *ws);
        deviations = blends.deviations;
        out.curve_clearance = blends.curve_clearance;
        out.blends_reduced = blends.reduced;
        out.blends_removed = blends.removed;
      }
    }
  }
  if (options.kind == TrajectoryKind::RestToRest) {
    out.trajectory = std::make_unique<Trajectory>(path, limits);
  } else {
    // A plan the model finds invalid (a test's collision course, a hand-written path) is run
    // without blends: nothing bounds its curves.
    BlendedPath blended(path, deviations);
    for (std::size_t p = 0; p < blended.pieces().size(); ++p) out.blends += blended.pieces()[p].arc ? 1 : 0;
    out.trajectory = std::make_unique<TimeOptimalTrajectory>(std::move(blended), limits);
  }
  return out;
}

}  // namespace safeplan::sim
