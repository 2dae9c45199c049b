#pragma once
// How far a trajectory may blend past its waypoints (issue 14). A blend leaves the straight
// segments the planner checked; the arc of each is checked here with the same continuous
// clearance (Algorithm 4), and a blend whose arc would come nearer an obstacle than the path
// does, by more than a margin, is halved until it does not (or removed: the trajectory then
// stops at that waypoint), so that the trajectory the simulation plays is as safe as the plan
// says.
//
// An arc's clearance is bounded from below through chords: each chord is checked as a
// straight segment, and no point of the arc is farther than the sagitta sigma (joint space)
// from its chord, over which no point of a link moves farther than sigma * max_slot sum_j R_j
// (the motion coefficients of Appendix A, Eq. 10); the chords are made fine enough that this
// slack, times the largest obstacle weight, is at most 0.1 mm. Self-collision is checked on
// the chords only (the arc is within 0.1 mm of them). The awareness deviation is not bounded
// on the arcs.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "safeplan/safety/path_cost.hpp"

namespace safeplan {

struct BlendLimits {
  /// [rad] per waypoint (as many as the path's), for BlendedPath; 0 at the ends and wherever
  /// no blend is safe.
  std::vector<double> deviations;
  /// [m] a lower bound on the blended curve's weighted clearance: the smallest of the path's
  /// (cost.total) and of every arc's bound.
  double curve_clearance = 0.0;
  std::size_t reduced = 0;  ///< inner waypoints whose blend was made smaller than asked
  std::size_t removed = 0;  ///< of which no blend was left
};

/// Each inner waypoint's blend deviation, at most `max_deviation` [rad] (>= 0), chosen so
/// that its arc's weighted clearance is at least the path's (cost.total, layer 1) minus
/// `margin` [m] (>= 0). Preconditions: `cost` is evaluator.pathCost(path) and valid; throws
/// std::invalid_argument otherwise.
BlendLimits limitBlends(const std::vector<Eigen::VectorXd>& path, const PathCost& cost, double max_deviation,
                        double margin, const CostEvaluator& evaluator, CostWorkspace& ws);

}  // namespace safeplan
