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
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "safeplan/base/error.hpp"
#include "safeplan/ompl/birrt_star.hpp"
#include "safeplan/safety/cost_profile.hpp"
#include "safeplan/safety/path_cost.hpp"
#include "safeplan/safety/path_shortening.hpp"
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

/// A start or goal the planner's model finds invalid (plan(), goalConfigurations()): an
/// InputError at the scenario's start_location or goal_location, typed so that a caller can
/// record which root it was without reading the message.
class RootError : public InputError {
 public:
  enum class Root { Start, Goal };
  RootError(const InputLocation& where, Root root, const std::string& message)
      : InputError(where.source, where.line, where.field, message), root_(root) {}
  Root root() const { return root_; }

 private:
  Root root_;
};

/// What follows the planner, whichever it is (issue 14).
enum class Shortener {
  None,              ///< "none": the planner's path as it is
  SafetyPreserving,  ///< "safe": shortenPath(), never worse on layer 1 of either objective (the default)
  /// "ompl-simplify-max": OMPL's PathSimplifier::simplifyMax on the same validity checker and
  /// motion validator, path length only (as MoveIt simplifies). A baseline for the
  /// comparison: it keeps the path valid, not its clearance or awareness.
  OmplSimplifyMax,
};
const char* shortenerName(Shortener shortener);
/// The shortener called `name`; throws SettingError naming `field` and the names expected.
Shortener parseShortener(const std::string& name, const std::string& field);

struct PlanRequest {
  std::string planner = "birrtstar";
  std::optional<double> time;               ///< [s]; unset: the scenario's planner.time
  std::uint64_t iterations = 0;             ///< 0: no iteration limit (whichever of time and iterations ends first)
  std::optional<int> threads;               ///< >= 0; unset: the scenario's (0: one per core); birrtstar only
  /// alpha_1 and alpha_2 of Eq. 2, both >= 0 with alpha_1 + alpha_2 = 1 (within 1e-9);
  /// alpha_2 unset: 1 - alpha_1; both unset: the scenario's. Written to PLAN.json as given.
  std::optional<double> alpha_clearance, alpha_awareness;
  std::optional<std::uint64_t> seed;        ///< unset: the scenario's
  std::vector<std::string> disabled;        ///< BiRRTStar features switched off, by name ("all": every one)
  /// [rad] steering step of every RRT-family planner; unset: the scenario's planner.range,
  /// and without one omplx::kDefaultRange.
  std::optional<double> range;
  /// birrtstar: stop once the best solution has at least this weighted clearance [m] and at
  /// most this deviation [rad] (either may be unset; both unset: no cost target).
  std::optional<double> target_clearance, target_awareness;
  int goal_configurations = 8;              ///< pose goals: IK solutions to root goal trees at
  /// The fixed reference cost of the timeline's g-score g(best, reference) (Eq. 2):
  /// (weighted clearance [m], awareness deviation [rad]), both finite, the deviation >= 0.
  /// Unset: the run's first solution's cost.
  std::optional<std::pair<double, double>> reference;
  /// After any planner: the safety-preserving shortening (shortenPath(), `shorten_attempts`
  /// candidate moves and at most kShorteningTimeFraction of the planning time), none, or
  /// OMPL's simplifyMax as a baseline.
  Shortener shortening = Shortener::SafetyPreserving;
  std::size_t shorten_attempts = 200;  ///< 1 to 10^6 (SafetyPreserving)
};

/// The share of the planning time the shortening may take at most (issue 14: at most 20 %).
inline constexpr double kShorteningTimeFraction = 0.2;

/// Every setting the run used, resolved (scenario defaults applied).
struct PlanSettings {
  std::string planner;
  double time = 0.0;
  std::uint64_t iterations = 0;
  unsigned int threads = 1;
  double alpha_clearance = 0.7, alpha_awareness = 0.3;
  double epsilon = 0.01;
  double sphere_tolerance = 0.01;  ///< [m] of the scenario's engine
  double exact_below = 0.0;        ///< [m] of the scenario's engine (0: spheres only)
  std::uint64_t seed = 1;
  double range = omplx::kDefaultRange;
  omplx::BiRRTStarFeatures features;  ///< birrtstar only
  std::optional<double> target_clearance, target_awareness;  ///< birrtstar only
  std::size_t goal_states = 1;
  std::optional<std::pair<double, double>> reference;  ///< as requested; unset: the first solution's cost
  Shortener shortening = Shortener::SafetyPreserving;
  std::size_t shorten_attempts = 0;  ///< SafetyPreserving only
  double shorten_time = 0.0;         ///< [s] the cap, kShorteningTimeFraction * time; SafetyPreserving only
};

/// What the shortening did, and the planner's own path and cost before it.
struct Shortening {
  std::vector<Eigen::VectorXd> raw_path;  ///< the planner's path, start to goal
  PathCost raw_cost;                      ///< Eq. 7 on it
  double raw_path_length = 0.0;           ///< [rad]
  Shortener by = Shortener::SafetyPreserving;
  std::size_t attempts = 0, accepted = 0, improving = 0;  ///< ShorteningResult's counts (SafetyPreserving)
  bool clock_ended = false;               ///< the time cap ended it, not the attempts
  double time = 0.0;                      ///< [s] wall-clock time it took
};

/// One timeline sample. For birrtstar all fields, `birrt` the planner's own sample; for the
/// OMPL planners the time, whether solved, the planner's own scalar cost of its current
/// solution (`ompl_cost`), and `best` / `g_score`.
///
/// `best` for an OMPL planner is the bi-objective cost (Eq. 7, the same safety model as
/// BiRRTStar's) of the planner's *current* solution: the latest one it reported through the
/// problem's intermediate-solution callback (RRTstar, InformedRRTstar, BITstar), or the path
/// it returned (RRTConnect and BiTRRT report none; their only solution is the one they stop
/// with, at the end of solve()). Not the best of its solutions by >_g: the baselines optimise
/// their own objective, so the bi-objective cost of their successive solutions may get worse,
/// and that is what the comparison should show; a best-so-far by >_g would also be a path the
/// planner never returns, and >_g is not transitive (cost.hpp), so "best so far" would
/// depend on the order of comparison.
struct PlanSample {
  double time = 0.0;
  bool solved = false;
  std::optional<omplx::ProgressSample> birrt;
  double ompl_cost = 0.0;
  std::optional<Cost> best;        ///< set whenever solved (both layers)
  std::optional<double> g_score;   ///< g(best, reference) of Eq. 2; set whenever solved
};

struct PlanOutcome {
  PlanSettings settings;
  bool solved = false;
  double first_solution_time = -1.0;      ///< [s], -1 when not solved
  double planning_time = 0.0;             ///< [s] the planner's solve() call
  std::vector<std::string> joint_names;   ///< group order
  /// Start to goal, the path to execute (shortened unless settings.shortening is None); empty when not
  /// solved. `cost`, `cost_from_goal`, `profile` and `path_length` are of this path.
  std::vector<Eigen::VectorXd> path;
  PathCost cost;                          ///< the path scored with the bi-objective cost (Eq. 7)
  Cost cost_from_goal = Cost::identity(); ///< Eq. 7 folded from the goal (costFromGoal(cost)); identity when not solved
  /// The state costs along the path (Fig. 16), at the scenario's awareness resolution of
  /// end-effector travel (costProfile()); empty when not solved.
  std::vector<ProfilePoint> profile;
  double cpu_time = 0.0;                  ///< [s] CPU time of the process, all threads, during solve()
  double path_length = 0.0;               ///< joint-space length [rad]
  std::vector<PlanSample> timeline;
  std::map<std::string, std::uint64_t> counters;
  std::shared_ptr<const SafetyModel> model;  ///< the model the path was planned and scored with
  std::optional<Shortening> shortening;   ///< set when solved and settings.shortening is not None
};

/// The scenario's safety model: obstacles and people's parts, the viewers, epsilon, the
/// awareness options and the weights alpha_1 (clearance), alpha_2 = 1 - alpha_1 (awareness).
std::shared_ptr<SafetyModel> makeSafetyModel(const Scenario& scenario, double alpha_clearance);
std::shared_ptr<SafetyModel> makeSafetyModel(const Scenario& scenario, double alpha_clearance, double alpha_awareness);

/// The goal configurations, all valid for `model`: a joint goal's configuration; for a pose
/// goal up to `count` distinct inverse-kinematics solutions (seeded by `seed`, the first
/// search started from the start configuration). With several tips (both arms) a pose goal
/// sets one link's pose: the joints that do not move it keep their start values in every
/// solution (IkOptions::hold), so the other arm stays where it starts. The one place where a pose goal's IK is
/// solved. Throws InputError at the scenario's goal_location when there is none: a joint
/// goal the model finds invalid, or a pose no valid configuration reaches.
std::vector<Eigen::VectorXd> goalConfigurations(const Scenario& scenario, const SafetyModel& model, int count,
                                                std::uint64_t seed);

/// Why `model` finds group configuration q invalid, in words ("" when it is valid): the
/// link and obstacle in contact and their exact distance, or the self-colliding pair, or the
/// joint outside its limits.
std::string invalidityReason(const SafetyModel& model, const Eigen::VectorXd& q);

/// Plans the scenario. Throws SettingError for an unknown planner or feature name or a
/// setting out of range (naming the setting), and RootError (an InputError) at the
/// scenario's start_location / goal_location when the planner's model finds the start or
/// every goal invalid (the sphere model is conservative by its tolerance: a start
/// loadScenario() accepts by the exact model may be within it), before any planning.
///
/// Reproducibility within one process (a batch runs many plans in one): plan() gives the
/// same outcome for the same scenario, request and seed, however many plans ran before it,
/// when the run stops on an iteration budget (a time budget depends on the machine) and
///  - birrtstar runs one thread (several instances share solutions as they find them);
///  - rrtconnect, rrtstar, rrtstar-clearance, bitrrt-clearance: always. Their state samplers
///    come from the joint space's sampler allocator, which seeds each from (seed, the number
///    of samplers allocated before it in this plan), and RRTstar's goal-bias generator is
///    re-seeded from the seed (ompl::RNG::setLocalSeed).
///  - informedrrtstar and bitstar are NOT reproducible after the first OMPL plan of the
///    process: they sample through OMPL's PathLengthDirectInfSampler, whose generator is a
///    private member seeded from OMPL's process-wide seed sequence (ompl::RNG::setSeed takes
///    effect only before the first generator exists; plan() calls it once per process, with
///    the first OMPL plan's seed), and which OMPL 1.5's public API gives no way to re-seed.
/// Ties in the nearest-neighbour structures (OMPL's GNAT picks pivots at random, with a
/// generator of the same process-wide sequence) would be another source, but the searches
/// are exact, so only states at exactly equal distances could be ordered differently.
PlanOutcome plan(const Scenario& scenario, const PlanRequest& request);

}  // namespace safeplan
