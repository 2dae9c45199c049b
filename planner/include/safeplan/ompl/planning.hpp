#pragma once
// Planning a scenario with a named planner: safeplan::BiRRTStar or one of OMPL's planners as
// a baseline, all on the same problem (the same joint space, validity checker and motion
// validator), every resulting path scored with the same bi-objective cost. The command line's
// `safeplan plan` is a thin layer over plan().
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safeplan/ompl/birrt_star.hpp"
#include "safeplan/safety/path_cost.hpp"
#include "safeplan/safety/safety_model.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace safeplan {

/// The planners plan() knows, by name:
///   birrtstar          safeplan::BiRRTStar, the bi-objective cost (paper §5)
///   rrtconnect         OMPL RRTConnect (feasibility only)
///   rrtstar            OMPL RRTstar minimising path length (the paper's comparison, §6.3.1)
///   rrtstar-clearance  OMPL RRTstar with MaximizeMinClearanceObjective on the weighted clearance
///   bitrrt-clearance   OMPL BiTRRT with the same objective
///   informedrrtstar    OMPL InformedRRTstar, path length
///   bitstar            OMPL BITstar, path length
const std::vector<std::string>& plannerNames();

struct PlanRequest {
  std::string planner = "birrtstar";
  std::optional<double> time;               ///< [s]; unset: the scenario's planner.time
  std::uint64_t iterations = 0;             ///< 0: no iteration limit (whichever of time and iterations ends first)
  std::optional<int> threads;               ///< >= 0; unset: the scenario's (0: one per core); birrtstar only
  /// alpha_1 and alpha_2 of Eq. 2, both >= 0 with alpha_1 + alpha_2 = 1 (within 1e-9);
  /// alpha_2 unset: 1 - alpha_1; both unset: the scenario's. Written to PLAN.json as given.
  std::optional<double> alpha_clearance, alpha_awareness;
  std::optional<std::uint64_t> seed;        ///< unset: the scenario's
  std::vector<std::string> disabled;        ///< BiRRTStar features switched off, by name
  double range = 0.4;                       ///< [rad] steering step of every RRT-family planner
  /// birrtstar: stop once the best solution has at least this weighted clearance [m] and at
  /// most this deviation [rad] (either may be unset; both unset: no cost target).
  std::optional<double> target_clearance, target_awareness;
  int goal_configurations = 8;              ///< pose goals: IK solutions to root goal trees at
};

/// Every setting the run used, resolved (scenario defaults applied).
struct PlanSettings {
  std::string planner;
  double time = 0.0;
  std::uint64_t iterations = 0;
  unsigned int threads = 1;
  double alpha_clearance = 0.7, alpha_awareness = 0.3;
  double epsilon = 0.01;
  std::uint64_t seed = 1;
  double range = 0.4;
  omplx::BiRRTStarFeatures features;  ///< birrtstar only
  std::optional<double> target_clearance, target_awareness;  ///< birrtstar only
  std::size_t goal_states = 1;
};

/// One timeline sample. For birrtstar all fields; for the OMPL planners the time, whether
/// solved and the planner's own scalar cost of its current solution.
struct PlanSample {
  double time = 0.0;
  bool solved = false;
  std::optional<omplx::ProgressSample> birrt;
  double ompl_cost = 0.0;
};

struct PlanOutcome {
  PlanSettings settings;
  bool solved = false;
  double first_solution_time = -1.0;      ///< [s], -1 when not solved
  double planning_time = 0.0;             ///< [s] the planner's solve() call
  std::vector<std::string> joint_names;   ///< group order
  std::vector<Eigen::VectorXd> path;      ///< start to goal; empty when not solved
  PathCost cost;                          ///< the path scored with the bi-objective cost (Eq. 7)
  double path_length = 0.0;               ///< joint-space length [rad]
  std::vector<PlanSample> timeline;
  std::map<std::string, std::uint64_t> counters;
  std::shared_ptr<const SafetyModel> model;  ///< the model the path was planned and scored with
};

/// The scenario's safety model: obstacles and people's parts, the viewers, epsilon, the
/// awareness options and the weights alpha_1 (clearance), alpha_2 = 1 - alpha_1 (awareness).
std::shared_ptr<SafetyModel> makeSafetyModel(const Scenario& scenario, double alpha_clearance);
std::shared_ptr<SafetyModel> makeSafetyModel(const Scenario& scenario, double alpha_clearance, double alpha_awareness);

/// The goal configurations, all valid for `model`: a joint goal's configuration; for a pose
/// goal up to `count` distinct inverse-kinematics solutions (seeded by `seed`, the first
/// search started from the start configuration). The one place where a pose goal's IK is
/// solved. Throws InputError at the scenario's goal_location when there is none: a joint
/// goal the model finds invalid, or a pose no valid configuration reaches.
std::vector<Eigen::VectorXd> goalConfigurations(const Scenario& scenario, const SafetyModel& model, int count,
                                                std::uint64_t seed);

/// Why `model` finds group configuration q invalid, in words ("" when it is valid): the
/// link and obstacle in contact and their exact distance, or the self-colliding pair, or the
/// joint outside its limits.
std::string invalidityReason(const SafetyModel& model, const Eigen::VectorXd& q);

/// Plans the scenario. Throws SettingError for an unknown planner or feature name or a
/// setting out of range (naming the setting), and InputError at the scenario's
/// start_location / goal_location when the planner's model finds the start or every goal
/// invalid (the sphere model is conservative by its tolerance: a start loadScenario()
/// accepts by the exact model may be within it), before any planning.
PlanOutcome plan(const Scenario& scenario, const PlanRequest& request);

}  // namespace safeplan
