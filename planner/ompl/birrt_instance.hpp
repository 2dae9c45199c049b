#pragma once
// One planner instance of BiRRTStar: its start tree, its goal tree set and the
// bi-directional search loop (§5, Algorithm 2 with the heuristics of §5.1). Single-threaded;
// instances meet only through the SolutionBoard.
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/datastructures/NearestNeighbors.h>

#include "safeplan/ompl/birrt_star.hpp"
#include "safeplan/ompl/safety_objective.hpp"
#include "solution_board.hpp"

namespace safeplan::omplx {

struct BiRRTStar::Instance {
  struct Motion {
    ompl::base::State* state = nullptr;
    Motion* parent = nullptr;
    std::vector<Motion*> children;
    Cost cost = Cost::identity();     ///< Eq. 7: the path from this tree's root to here
    Cost segment = Cost::identity();  ///< Eq. 4: the segment parent -> here (identity at a root)
    Cost state_cost;                  ///< Eq. 3: this state alone
    bool start_tree = true;
    bool removed = false;
    /// Added in the anytime phase (§5.1.4): only the segment's validity and clearance are
    /// known; its awareness, the state cost and the path cost wait for completeCosts().
    bool pending = false;
  };
  struct Tree {
    bool start = true;
    std::shared_ptr<ompl::NearestNeighbors<Motion*>> nn;
    std::vector<Motion*> roots;
  };

  Instance(const ompl::base::SpaceInformationPtr& si, const SafetyObjective& objective, const BiRRTStarSettings& settings,
           std::size_t index, SolutionBoard& board, const std::vector<const ompl::base::State*>& starts,
           const std::vector<const ompl::base::State*>& goals);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  /// The search loop, until the board asks to stop or the budget is spent; `watch` (may be
  /// null) is called before every iteration.
  void run(const std::function<void()>* watch = nullptr);
  /// Roots that passed the validity check (a run needs at least one of each).
  bool hasRoots() const { return !start_tree_.roots.empty() && !goal_tree_.roots.empty(); }

  const Tree& startTree() const { return start_tree_; }
  const Tree& goalTree() const { return goal_tree_; }

 private:
  enum class Step { Trapped, Advanced, Reached };
  struct StepResult {
    Step step = Step::Trapped;
    Motion* motion = nullptr;
  };

  bool optimizing() const { return !settings_.features.anytime || bound_.has_value(); }
  Motion* newMotion(const ompl::base::State* state, const Cost& state_cost, bool start_tree);
  Motion* addRoot(Tree& tree, const ompl::base::State* state);
  void sample(ompl::base::State* out, bool& forced);
  void sampleBall(const BiRRTStarSolution& solution, ompl::base::State* out);
  Cost optimisticCost(const Cost& state_cost) const;
  bool cannotImprove(const Cost& optimistic) const;
  StepResult steer(Tree& tree, const ompl::base::State* target, bool may_reject);
  Motion* insert(Tree& tree, ompl::base::State* state, const Cost& state_cost, Motion* nearest);
  void rewire(Motion* m, const std::vector<Motion*>& neighbours, const std::vector<SegmentCost>& known,
              const std::vector<bool>& have);
  SegmentCost segmentCost(const Motion* a, const ompl::base::State* b);
  void connect(Tree& tree, Motion* target);
  void recordConnection(Motion* a, Motion* b);
  std::optional<BiRRTStarSolution> solutionThrough(Motion* start_side, Motion* goal_side) const;
  void reevaluateConnections();
  void improve(BiRRTStarSolution solution);
  void completeCosts();
  void completeMotion(Motion* m);
  void completeChain(Motion* m);
  void setBound(const Cost& bound);
  void pullShared();
  void prune();
  void removeSubtree(Tree& tree, Motion* m);
  static bool isAncestor(const Motion* candidate, const Motion* of);
  static void propagate(Motion* m);
  std::size_t neighbourCount(const Tree& tree) const;

  ompl::base::SpaceInformationPtr si_;
  const SafetyObjective& objective_;
  const BiRRTStarSettings& settings_;
  CostWeights weights_;
  std::size_t index_;
  SolutionBoard& board_;
  InstanceCounters& counters_;
  std::unique_ptr<CostWorkspace> ws_;
  std::mt19937_64 rng_;
  std::vector<std::unique_ptr<Motion>> motions_;  // owns every motion (removed ones too)
  Tree start_tree_, goal_tree_;
  Cost start_state_cost_, goal_state_cost_best_;  // roots' state costs; goal: componentwise best
  std::vector<std::pair<Motion*, Motion*>> connections_;  // (start-tree motion, goal-tree motion), same state
  std::optional<BiRRTStarSolution> own_best_;
  std::optional<Cost> bound_;             // the best cost known here (own or shared)
  std::optional<BiRRTStarSolution> bias_solution_;  // the solution local biasing works on
  std::uint64_t seen_version_ = 0;
  std::deque<std::vector<double>> forced_;  // C-Forest: shared states still to insert
  bool rewired_since_reevaluation_ = false;
  bool pending_costs_ = false;  // some motions are pending
  std::uint64_t iteration_ = 0;
  std::size_t dof_;
};

}  // namespace safeplan::omplx
