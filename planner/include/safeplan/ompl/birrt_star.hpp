#pragma once
// safeplan::BiRRTStar: the paper's bi-directional RRT* (§5) as an OMPL planner.
//
// Algorithm 2 (choose parent and rewire by >_g of Eq. 2) in a start tree and a goal tree
// set (several goal roots, e.g. inverse-kinematics solutions of an end-effector pose, in one
// shared structure, §5), grown RRT-Connect style: extend one side toward a sample, then
// connect the other side to the new state (Fig. 5). Every heuristic of §5.1 is a feature
// that is on by default and can be switched off by name:
//
//   rejection        §5.1.1  reject a sample whose optimistic cost (Eq. 8) cannot beat the best
//   fast_estimation  §5.1.2  Algorithm 3: neighbours ranked by Eq. 9, exact costs only while useful
//   local_biasing    §5.1.3  sample in the ball through the ends of the best path's worst segment
//   anytime          §5.1.4  plain RRT-Connect (nearest parent, no rewiring) until a first solution
//   layer2           §5.1.5  the layer-2 tie rule against minimax side effects
//   cforest          §5.1.6  N instances in threads share the states of the best solution
//   pruning          §5.1.7  remove tree states whose optimistic cost cannot beat the best
//
// The problem definition's optimization objective must be a safeplan::omplx::SafetyObjective
// (it carries the bi-objective cost); the space must be the joint space of its group
// (joint_space.hpp). Segment validity comes from the objective's segment cost, which is the
// same continuous check as ClearanceMotionValidator (Algorithm 4 and the self-collision
// bisection), computed once per segment together with the cost.
//
// Stops on the termination condition (time), on an iteration budget, or when a cost target
// is met; the best solution so far is available at any moment (bestSolution()). With one
// thread, a fixed seed and an iteration budget, a run is reproducible.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ompl/base/Planner.h>

#include "safeplan/safety/cost.hpp"

namespace safeplan::omplx {

struct BiRRTStarFeatures {
  bool rejection = true;
  bool fast_estimation = true;
  bool local_biasing = true;
  bool anytime = true;
  bool layer2 = true;
  bool cforest = true;
  bool pruning = true;

  /// The feature names above, in that order.
  static const std::vector<std::string>& names();
  /// The flag of a feature by name; nullptr for an unknown name.
  bool* flag(const std::string& name);
  /// A feature's value by name; throws std::invalid_argument for an unknown name.
  bool value(const std::string& name) const;
};

/// [rad] The default steering step of BiRRTStar and of every OMPL baseline (joint-space
/// Euclidean length), where neither the request nor the scenario (`planner: {range: R}`) sets
/// one. The paper names no step. Measured with one binary (b6a015b), RRTConnect on
/// MotionBenchMaker's bookshelf problems (118, both arms, 5 s, seed 1) solves 108 with 0.4 rad,
/// 105 with 0.7, 88 with 1 and 27 with 2: a long extension is blocked in the shelves. In the
/// open, longer is better: on balloons.yaml BiRRTStar's median weighted clearance at 0.25 s
/// is 0.042 / 0.088 / 0.10 / 0.11 m with 0.4 / 0.7 / 1 / 2 rad (seeds 1-30). 0.7 rad loses
/// 3 bookshelf problems of 108 and keeps 80 % of the open scene's clearance; scenarios with
/// room set a longer step (balloons.yaml, both_arms.yaml: 2 rad). README, "The steering step".
inline constexpr double kDefaultRange = 0.7;

struct BiRRTStarSettings {
  BiRRTStarFeatures features;
  double range = kDefaultRange;        ///< [rad] steering step, joint-space Euclidean length
  unsigned int threads = 1;            ///< planner instances (C-Forest or independent); 0: one per core
  std::uint64_t seed = 1;              ///< instance i draws from seed + i
  std::uint64_t max_iterations = 0;    ///< iteration budget over all instances; 0: none
  double local_bias_probability = 0.25;  ///< share of samples drawn by local biasing once solved
  /// Stop as soon as the best solution has at least this weighted clearance [m] and at most
  /// this deviation [rad] (layer 1). Unset: no cost target.
  std::optional<double> target_clearance, target_awareness;
  /// The reference of the g-score in the timeline (Eq. 2: g(best, reference)); unset: the
  /// first solution's cost.
  std::optional<Cost> reference;
  double timeline_period = 0.01;  ///< [s] between timeline samples (and at each improvement)
};

/// The planner's counters (Fig. 14 plots states and rewire tests). One template for the
/// totals (T = std::uint64_t) and for each instance's own (T = std::atomic<std::uint64_t>:
/// written by the instance's thread, read by anyone).
template <class T>
struct CounterSet {
  T iterations{};
  T states{};               ///< states in the trees (all instances, for the totals)
  T rewire_tests{};         ///< exact segment costs computed for choose-parent and rewire options
  T rejected{};             ///< samples rejected by §5.1.1
  T pruned{};               ///< states removed by §5.1.7
  T segment_evaluations{};  ///< every exact segment cost computed
  T connections{};          ///< times the two sides met
  T shared_received{};      ///< C-Forest solutions taken from other instances
  T states_generated{};     ///< new states steered to (before rejection, the contact test or insertion)
  /// Choose-parent and rewire candidates (Algorithm 2's two loops) whose exact segment cost
  /// fast estimation (§5.1.2, Algorithm 3 with Eq. 9's optimistic estimate) made
  /// unnecessary; 0 with fast_estimation off. rewire_tests + rewire_skipped: the candidates.
  T rewire_skipped{};
};
using BiRRTStarCounters = CounterSet<std::uint64_t>;

/// Calls f(name, set.counter...) for every counter, with the same counter of each set: the
/// one list of the counters' names (as PLAN.json writes them), in this order.
template <class F, class... Sets>
void forEachCounter(F&& f, Sets&... sets) {
  f("iterations", sets.iterations...);
  f("states", sets.states...);
  f("rewire_tests", sets.rewire_tests...);
  f("rejected", sets.rejected...);
  f("pruned", sets.pruned...);
  f("segment_evaluations", sets.segment_evaluations...);
  f("connections", sets.connections...);
  f("shared_received", sets.shared_received...);
  f("states_generated", sets.states_generated...);
  f("rewire_skipped", sets.rewire_skipped...);
}

/// One sample of the statistics over time.
struct ProgressSample {
  double time = 0.0;        ///< [s] since solve() started
  bool solved = false;
  bool improvement = false; ///< taken at an improvement of the best solution
  Cost best;                ///< best solution's cost (both objectives, both layers); when solved
  double g_score = 0.0;     ///< g(best, reference) of Eq. 2; when solved
  BiRRTStarCounters counters;  ///< totals over all instances at that time
};

struct BiRRTStarSolution {
  std::vector<Eigen::VectorXd> path;  ///< waypoints, start to goal, group order
  std::vector<Cost> segments;         ///< Eq. 4 of each segment
  Cost cost;                          ///< Eq. 7 folded from the start
  double time = 0.0;                  ///< [s] since solve() started, when found
  int instance = 0;                   ///< which planner instance found it
};

class SolutionBoard;

class BiRRTStar : public ompl::base::Planner {
 public:
  explicit BiRRTStar(const ompl::base::SpaceInformationPtr& si, BiRRTStarSettings settings = {});
  ~BiRRTStar() override;

  const BiRRTStarSettings& settings() const { return settings_; }
  void setSettings(const BiRRTStarSettings& settings) { settings_ = settings; }

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  /// The vertices and edges of instance 0's trees after solve().
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// The best solution so far (thread-safe; during solve() too).
  std::optional<BiRRTStarSolution> bestSolution() const;
  /// Timeline of the last solve() (thread-safe).
  std::vector<ProgressSample> timeline() const;
  BiRRTStarCounters counters() const;
  /// Time of the first solution of the last solve(), -1 if none [s].
  double firstSolutionTime() const;

  struct Instance;

 private:
  BiRRTStarSettings settings_;
  std::shared_ptr<SolutionBoard> board_;
  std::vector<std::unique_ptr<Instance>> instances_;
};

}  // namespace safeplan::omplx
