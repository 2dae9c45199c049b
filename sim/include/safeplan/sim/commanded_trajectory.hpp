#pragma once
// The trajectory a simulation commands its joint motors to follow (issue 14): a plan's
// polyline either run rest to rest along each segment (Trajectory) or time-optimally along
// circular blends (TimeOptimalTrajectory) whose deviations limitBlends() chose so that the
// blended curve keeps the plan's weighted clearance within a margin. The planner's safety
// model (the scenario's engine, as plan() builds it) scores the plan and checks the arcs,
// so the clearance the plan claims and the bound on the curve are the same quantity.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safeplan/safety/safety_model.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/time_parameterization.hpp"

namespace safeplan::sim {

enum class TrajectoryKind {
  TimeOptimal,  ///< along circular blends, as fast as the limits allow (the default)
  RestToRest,   ///< stops at every waypoint, never leaves the checked segments
};

/// "time-optimal", "rest-to-rest".
const char* trajectoryKindName(TrajectoryKind kind);
/// The kind named `name`; throws SettingError naming `field` and the names expected.
TrajectoryKind parseTrajectoryKind(const std::string& name, const std::string& field);

struct TrajectoryOptions {
  TrajectoryKind kind = TrajectoryKind::TimeOptimal;
  double max_deviation = 0.05;  ///< [rad] the largest blend deviation, >= 0 (time-optimal)
  double blend_margin = 0.005;  ///< [m] how far the curve's weighted clearance may fall below the plan's, >= 0
};

struct CommandedTrajectory {
  std::unique_ptr<JointTrajectory> trajectory;
  /// The planner's model of the scene the plan was made for (the scenario's engine, as plan()
  /// builds it); null for a plan of one waypoint.
  std::shared_ptr<const SafetyModel> model;
  /// [m] Eq. 7's layer-1 weighted clearance of the plan's polyline by the planner's model;
  /// unset for a plan of one waypoint or one the model finds invalid (then nothing is blended).
  std::optional<double> plan_clearance;
  /// [m] a lower bound on the commanded curve's weighted clearance (limitBlends()): equal to
  /// plan_clearance rest to rest; unset where plan_clearance is.
  std::optional<double> curve_clearance;
  std::size_t blends = 0;          ///< inner waypoints passed without stopping
  std::size_t blends_reduced = 0;  ///< inner waypoints whose blend limitBlends() made smaller
  std::size_t blends_removed = 0;  ///< of which it left none (the arm stops there)
};

/// The trajectory for `path` (group joints, at least one waypoint) under `limits`. Throws
/// std::invalid_argument for options out of range or a path the trajectories reject.
CommandedTrajectory commandedTrajectory(const Scenario& scenario, const std::vector<Eigen::VectorXd>& path,
                                        const TrajectoryLimits& limits, const TrajectoryOptions& options);

}  // namespace safeplan::sim
