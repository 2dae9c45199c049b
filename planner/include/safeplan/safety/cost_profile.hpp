#pragma once
// The cost along a path, state by state (paper Fig. 16): the weighted clearance and the
// awareness deviation (Eq. 3) plotted against the end effectors' travel from the start.
#include <vector>

#include <Eigen/Core>

#include "safeplan/safety/cost.hpp"
#include "safeplan/safety/path_cost.hpp"
#include "safeplan/safety/safety_model.hpp"

namespace safeplan {

struct ProfilePoint {
  /// [m] end-effector travel from the first waypoint: from sample to sample, the distance
  /// moved by the tip that moved farthest (with one tip, its travel; with both arms, the
  /// farther-moving gripper's at each step)
  double s = 0.0;
  double weighted_clearance = 0.0;  ///< [m] Eq. 3, first row, at this state
  double awareness = 0.0;           ///< [rad] Eq. 3, second row, at this state
};

/// The state costs along the straight segments of `path` (waypoints in group order): at
/// every waypoint, and between them at states so close that no tip of the group moves more
/// than `resolution` [m] from one to the next (Eq. 10's motion bound of each tip, so the
/// spacing holds for the real travel, not only for a linear estimate). `s` sums, from sample
/// to sample, the largest straight distance any tip moved: with one tip the polyline through
/// its samples, at most `resolution` apart and at most the arc length of its travel; with
/// several, at least every tip's own polyline and at most the sum of theirs. An empty path gives an
/// empty profile. Throws std::invalid_argument for a non-positive resolution or a waypoint of
/// the wrong size.
std::vector<ProfilePoint> costProfile(const SafetyModel& model, const std::vector<Eigen::VectorXd>& path,
                                      double resolution);

}  // namespace safeplan
