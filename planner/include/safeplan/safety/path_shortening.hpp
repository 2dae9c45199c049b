#pragma once
// Shortening a path without making it less safe (issue 14). The paper's cost (Eq. 7) has no
// length term: once the start and goal fix the worst clearance and deviation, every detour
// costs the same, and BiRRTStar's paths wander (21 rad of joint travel where the straight
// line is 3.8). The moves are those of OMPL's PathSimplifier (shortcuts between two vertices,
// and between two points inside segments), each accepted only when no new segment is worse
// on layer 1 than the path as it stands, in either objective: weighted clearance not lower,
// awareness deviation not higher, each new segment checked by the same continuous clearance
// (Algorithm 4) and awareness as the planner's. Eq. 7's layer 1 is the worst of the segments
// (Eq. 6), so the path's layer-1 cost never gets worse, move by move.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "safeplan/safety/path_cost.hpp"

namespace safeplan {

struct ShorteningOptions {
  /// Candidate moves drawn, two a round (one that makes no move, such as two points drawn in
  /// one segment, counts too; each other checks one to three new segments). The budget that
  /// keeps a run deterministic: the same seed and path give the same result.
  std::size_t attempts = 200;
  /// [s] Wall-clock cap, 0 for none; the run ends at whichever of the two comes first (only
  /// a run ended by the clock depends on the machine's speed).
  double time = 0.0;
  std::uint64_t seed = 1;
  /// [rad] A move must shorten the path by at least this (joint-space length).
  double min_gain = 1e-4;
};

struct ShorteningResult {
  std::vector<Eigen::VectorXd> path;  ///< start to goal, the start and goal unchanged
  PathCost cost;                      ///< evaluator.pathCost(path)
  double length = 0.0;                ///< [rad] joint-space length of `path`
  std::size_t attempts = 0;           ///< candidate moves drawn (at most options.attempts)
  std::size_t drops_tried = 0;        ///< vertices the final pass tried to drop
  std::size_t accepted = 0;           ///< of which applied
  std::size_t improving = 0;          ///< of the applied, those that also made layer 1 better
  bool clock_ended = false;           ///< the time cap, not the attempt budget, ended the run
};

/// The joint-space length of a path: the sum of its segments' Euclidean lengths [rad].
double jointSpaceLength(const std::vector<Eigen::VectorXd>& path);

/// Shortens `path` (waypoints in group order, start to goal) by shortcuts whose new segments
/// are each valid and no worse on layer 1, in either objective, than the path's cost as it
/// stands; of the two candidates drawn per round (a shortcut between two vertices, one
/// between two points inside segments), one that also makes the cost better is preferred,
/// else the one that shortens more. A final pass then tries once to drop each inner vertex
/// (the segment joining its neighbours judged the same way). Layer 2 (§5.1.5), the tie rule
/// of Eq. 2's comparison, is not held: it may change either way.
///
/// Preconditions: `path` has at least 2 waypoints of the group's dof, and `cost` is
/// evaluator.pathCost(path) and valid. Throws std::invalid_argument otherwise. `ws` is a
/// workspace of `evaluator`.
ShorteningResult shortenPath(const std::vector<Eigen::VectorXd>& path, const PathCost& cost,
                             const CostEvaluator& evaluator, CostWorkspace& ws, const ShorteningOptions& options);

}  // namespace safeplan
