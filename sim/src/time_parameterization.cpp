#include "safeplan/sim/time_parameterization.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace safeplan::sim {

void checkTrajectoryLimits(const TrajectoryLimits& limits, const char* what) {
  const Eigen::Index n = limits.velocity.size();
  if (n == 0 || limits.acceleration.size() != n) {
    throw std::invalid_argument(std::string(what) + ": velocity and acceleration limits must have one entry per joint");
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    for (const double v : {limits.velocity[j], limits.acceleration[j]}) {
      if (!std::isfinite(v) || !(v > 0.0)) {
        throw std::invalid_argument(std::string(what) + ": limit of joint " + std::to_string(j) +
                                    " must be finite and positive");
      }
    }
  }
}

JointTrajectory::JointTrajectory(TrajectoryLimits limits, const char* what) : limits_(std::move(limits)) {
  checkTrajectoryLimits(limits_, what);
}

Trajectory::Trajectory(std::vector<Eigen::VectorXd> waypoints, TrajectoryLimits limits)
    : JointTrajectory(std::move(limits), "time parameterization"), waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw std::invalid_argument("time parameterization: the path has no waypoint");
  const Eigen::Index n = limits_.velocity.size();
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    if (waypoints_[i].size() != n) {
      throw std::invalid_argument("time parameterization: waypoint " + std::to_string(i) + " has " +
                                  std::to_string(waypoints_[i].size()) + " values, expected " + std::to_string(n));
    }
    if (!waypoints_[i].allFinite()) {
      throw std::invalid_argument("time parameterization: waypoint " + std::to_string(i) + " is not finite");
    }
  }
  times_.push_back(0.0);
  for (std::size_t i = 0; i + 1 < waypoints_.size(); ++i) {
    profiles_.push_back(profileFor(waypoints_[i + 1] - waypoints_[i], limits_));
    times_.push_back(times_.back() + profiles_.back().duration);
  }
}

Trajectory::Profile Trajectory::profileFor(const Eigen::VectorXd& delta, const TrajectoryLimits& limits) {
  // Limits on the path parameter s in [0, 1]: joint j moves delta_j ds, so |ds/dt| <= v_j/|delta_j|
  // and |d2s/dt2| <= a_j/|delta_j|; the tightest joint sets both.
  double v = std::numeric_limits<double>::infinity();
  double a = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < delta.size(); ++j) {
    const double d = std::abs(delta[j]);
    if (d == 0.0) continue;
    v = std::min(v, limits.velocity[j] / d);
    a = std::min(a, limits.acceleration[j] / d);
  }
  Profile p;
  if (!std::isfinite(v)) return p;  // a repeated waypoint: no motion, no time
  p.accel = a;
  if (v * v / a >= 1.0) {
    // Triangle: the peak speed is never reached; half the way accelerating, half braking.
    p.accel_time = std::sqrt(1.0 / a);
    p.peak = a * p.accel_time;
    p.duration = 2.0 * p.accel_time;
  } else {
    // Trapezoid: ramps of v/a each cover v^2/(2a); the cruise covers the rest at speed v.
    p.accel_time = v / a;
    p.peak = v;
    p.duration = 1.0 / v + v / a;
  }
  return p;
}

void Trajectory::sample(double t, TrajectoryPoint& out) const {
  const Eigen::Index n = limits_.velocity.size();
  out.position.resize(n);
  out.velocity.resize(n);
  out.acceleration.resize(n);
  if (!(t > 0.0) || profiles_.empty()) {  // also NaN: the start
    out.position = waypoints_.front();
    out.velocity.setZero();
    out.acceleration.setZero();
    return;
  }
  if (t >= times_.back()) {
    out.position = waypoints_.back();
    out.velocity.setZero();
    out.acceleration.setZero();
    return;
  }
  // The segment containing t: the last waypoint time <= t.
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  std::size_t i = static_cast<std::size_t>(it - times_.begin()) - 1;
  while (i + 1 < times_.size() && profiles_[i].duration == 0.0) ++i;  // skip repeated waypoints
  const Profile& p = profiles_[i];
  const double tau = std::clamp(t - times_[i], 0.0, p.duration);
  double s, ds, dds;
  if (tau < p.accel_time) {
    s = 0.5 * p.accel * tau * tau;
    ds = p.accel * tau;
    dds = p.accel;
  } else if (tau <= p.duration - p.accel_time) {
    s = 0.5 * p.accel * p.accel_time * p.accel_time + p.peak * (tau - p.accel_time);
    ds = p.peak;
    dds = 0.0;
  } else {
    const double r = p.duration - tau;  // time left: the braking ramp mirrors the first
    s = 1.0 - 0.5 * p.accel * r * r;
    ds = p.accel * r;
    dds = -p.accel;
  }
  const Eigen::VectorXd& qa = waypoints_[i];
  const Eigen::VectorXd& qb = waypoints_[i + 1];
  out.position = qa + s * (qb - qa);
  out.velocity = ds * (qb - qa);
  out.acceleration = dds * (qb - qa);
}

}  // namespace safeplan::sim
