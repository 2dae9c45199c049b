#pragma once
// Time parameterization of a planned path (issue 5): the joint-space polyline of PLAN.json
// becomes a trajectory q(t) the simulated joint motors track.
//
// Every segment is run rest to rest along its straight line: q(t) = q_i + s(t) (q_{i+1} - q_i)
// with one trapezoidal (or triangular) profile s(t) shared by all joints, scaled so that the
// joint nearest its velocity or acceleration limit just meets it. So every joint stays within
// its own limits, all joints arrive together at each waypoint, and the arm never leaves the
// straight segments the planner checked for clearance (Appendix A checks segments, not the
// curves that blending through a waypoint would draw). Pure: no physics here.
#include <vector>

#include <Eigen/Core>

namespace safeplan::sim {

struct TrajectoryLimits {
  Eigen::VectorXd velocity;      ///< [rad/s] per joint, > 0
  Eigen::VectorXd acceleration;  ///< [rad/s^2] per joint, > 0
};

/// Throws std::invalid_argument unless both limits have one entry per joint (as many, at
/// least one), each finite and positive (`what` names the caller in the message).
void checkTrajectoryLimits(const TrajectoryLimits& limits, const char* what);

/// One point of the trajectory, joint order of the path.
struct TrajectoryPoint {
  Eigen::VectorXd position;      ///< [rad]
  Eigen::VectorXd velocity;      ///< [rad/s]
  Eigen::VectorXd acceleration;  ///< [rad/s^2]
};

/// A joint trajectory q(t) for the simulated motors to track, from rest at its first point
/// to rest at its last: rest to rest along each segment (Trajectory, below), or time-optimal
/// along circular blends (TimeOptimalTrajectory). Sampled once per physics step, so one
/// virtual call there is nothing.
class JointTrajectory {
 public:
  virtual ~JointTrajectory() = default;
  virtual double duration() const = 0;
  /// The state at time t [s]; before 0 the first point, after duration() the last, at rest.
  virtual void sample(double t, TrajectoryPoint& out) const = 0;

  std::size_t dof() const { return static_cast<std::size_t>(limits_.velocity.size()); }
  const TrajectoryLimits& limits() const { return limits_; }
  TrajectoryPoint at(double t) const {
    TrajectoryPoint p;
    sample(t, p);
    return p;
  }

 protected:
  /// Checks the limits (checkTrajectoryLimits, `what` naming the kind in its message).
  JointTrajectory(TrajectoryLimits limits, const char* what);

  TrajectoryLimits limits_;
};

class Trajectory final : public JointTrajectory {
 public:
  /// Waypoints all of the same size as the limits (at least one). Repeated waypoints are kept
  /// and take no time. Throws std::invalid_argument for an empty path, mismatched sizes, or a
  /// limit that is not finite and positive, or a waypoint value that is not finite.
  Trajectory(std::vector<Eigen::VectorXd> waypoints, TrajectoryLimits limits);

  double duration() const override { return times_.back(); }
  const std::vector<Eigen::VectorXd>& waypoints() const { return waypoints_; }
  /// Arrival time [s] at every waypoint; the first is 0.
  const std::vector<double>& waypointTimes() const { return times_; }

  /// `out` is resized once; no allocation afterwards.
  void sample(double t, TrajectoryPoint& out) const override;

 private:
  // The rest-to-rest profile s(tau) of one segment, tau in [0, duration].
  struct Profile {
    double duration = 0.0;    // [s]
    double accel_time = 0.0;  // [s] each of the acceleration and deceleration phases
    double peak = 0.0;        // peak ds/dt [1/s]
    double accel = 0.0;       // d2s/dt2 during the ramps [1/s^2]
  };
  static Profile profileFor(const Eigen::VectorXd& delta, const TrajectoryLimits& limits);

  std::vector<Eigen::VectorXd> waypoints_;
  std::vector<Profile> profiles_;  // one per segment
  std::vector<double> times_;      // one per waypoint
};

}  // namespace safeplan::sim
