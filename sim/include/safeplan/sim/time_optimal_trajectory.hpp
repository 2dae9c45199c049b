#pragma once
// A trajectory that does not stop at every waypoint (issue 14): the path's polyline with
// circular blends (BlendedPath) run as fast as the joints' velocity and acceleration limits
// allow along it.
//
// The speed profile is the time-optimal one on a grid of the arc length s (steps of at most
// `step`, every piece boundary and stop a grid point), found as TOPP-RA does it (Pham and
// Pham, "A New Approach to Time-Optimal Path Parameterization Based on Reachability
// Analysis", IEEE T-RO 2018): with u = (ds/dt)^2, and x = d2s/dt2 constant on each grid
// interval of length h (so u_{k+1} = u_k + 2 h x_k), a joint's velocity is q'_j(s) sqrt(u)
// and its acceleration q'_j(s) x + q''_j(s) u: the limits are linear in (u, x). A backward
// pass finds at each grid point the largest u from which the rest can still be run within
// the limits and stopped at the end (and at every stop) — a convex set, an interval [0,
// u_max] here; a forward pass then takes, from rest, the largest x that keeps u within it.
// The limits are required at both ends of every interval, so they hold at every grid point
// and on the straight pieces everywhere; on an arc, between grid points, within the
// second-order error of the grid.
#include <vector>

#include <Eigen/Core>

#include "safeplan/model/blended_path.hpp"
#include "safeplan/sim/time_parameterization.hpp"

namespace safeplan::sim {

struct TimeOptimalOptions {
  /// [rad] How far a blend may pass from its waypoint (BlendedPath); 0: none, the arm stops
  /// at every inner waypoint (the rest-to-rest motion, each segment in the least time).
  double max_deviation = 0.05;
  /// [rad] The largest grid step along the path.
  double step = 1e-3;
};

class TimeOptimalTrajectory final : public JointTrajectory {
 public:
  /// Waypoints all of the limits' size (at least one, finite). Throws std::invalid_argument
  /// for bad waypoints, limits that are not finite and positive, options out of range, or a
  /// grid beyond 10^7 points.
  TimeOptimalTrajectory(const std::vector<Eigen::VectorXd>& waypoints, TrajectoryLimits limits,
                        TimeOptimalOptions options = {});
  /// Along `path` as given (e.g. with the per-waypoint deviations limitBlends() chose), grid
  /// steps of at most `step` [rad]. Throws as above.
  TimeOptimalTrajectory(BlendedPath path, TrajectoryLimits limits, double step = 1e-3);

  double duration() const override { return times_.back(); }
  const BlendedPath& path() const { return path_; }
  void sample(double t, TrajectoryPoint& out) const override;

 private:
  BlendedPath path_;
  // The grid: arc length, the piece each interval lies on, (ds/dt)^2, d2s/dt2 on the
  // interval that starts there, and the time at each grid point.
  std::vector<double> s_, u_, x_, times_;
  std::vector<std::size_t> piece_;
};

}  // namespace safeplan::sim
