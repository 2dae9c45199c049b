#include "safeplan/sim/time_optimal_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace safeplan::sim {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxGridPoints = 10'000'000;

// The path's first and second derivatives at both ends of one grid interval, on the piece the
// interval lies on.
struct IntervalGeometry {
  Eigen::VectorXd q, dq0, ddq0, dq1, ddq1;
};

// The values of x = d2s/dt2 on an interval of length h that keep every joint within its
// limits at both ends, from u = (ds/dt)^2 at its start, with u at its end within [0, u_end_max].
struct XRange {
  double lo = -kInfinity, hi = kInfinity;
  bool feasible = true;
  // c x + d in [-a, a].
  void bound(double c, double d, double a) {
    if (std::abs(c) < 1e-12) {
      if (std::abs(d) > a * (1.0 + 1e-9)) feasible = false;
      return;
    }
    double l = (-a - d) / c, h = (a - d) / c;
    if (c < 0.0) std::swap(l, h);
    lo = std::max(lo, l);
    hi = std::min(hi, h);
  }
  bool ok() const { return feasible && lo <= hi + 1e-12 * (1.0 + std::abs(hi)); }
};

// The largest u = (ds/dt)^2 the velocity limits allow along tangent dq.
double velocityBound(const Eigen::VectorXd& dq, const Eigen::VectorXd& v) {
  double u = kInfinity;
  for (Eigen::Index j = 0; j < dq.size(); ++j) {
    if (dq[j] != 0.0) u = std::min(u, v[j] * v[j] / (dq[j] * dq[j]));
  }
  return u;
}

XRange xRange(const IntervalGeometry& g, double h, double u, double u_end_max, const TrajectoryLimits& limits) {
  XRange r;
  r.lo = -u / (2.0 * h);  // u at the end >= 0
  r.hi = (u_end_max - u) / (2.0 * h);
  const Eigen::VectorXd& a = limits.acceleration;
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    r.bound(g.dq0[j], g.ddq0[j] * u, a[j]);  // at the start: q' x + q'' u
    // At the end, u + 2 h x: (q' + 2 h q'') x + q'' u.
    r.bound(g.dq1[j] + 2.0 * h * g.ddq1[j], g.ddq1[j] * u, a[j]);
  }
  return r;
}

}  // namespace

TimeOptimalTrajectory::TimeOptimalTrajectory(const std::vector<Eigen::VectorXd>& waypoints, TrajectoryLimits limits,
                                             TimeOptimalOptions options)
    : TimeOptimalTrajectory(BlendedPath(waypoints, options.max_deviation), std::move(limits), options.step) {}

TimeOptimalTrajectory::TimeOptimalTrajectory(BlendedPath path, TrajectoryLimits limits, double step)
    : JointTrajectory(std::move(limits), "time-optimal trajectory"), path_(std::move(path)) {
  if (path_.dof() != static_cast<std::size_t>(limits_.velocity.size())) {
    throw std::invalid_argument("time-optimal trajectory: the waypoints have " + std::to_string(path_.dof()) +
                                " values, the limits " + std::to_string(limits_.velocity.size()));
  }
  if (!(step > 0.0) || !std::isfinite(step)) {
    throw std::invalid_argument("time-optimal trajectory: the grid step must be finite and > 0");
  }

  // The grid: every piece in at least two intervals (a piece between two stops must speed up
  // and slow down, which one interval of constant x cannot).
  s_.push_back(0.0);
  std::vector<bool> stop{false};
  std::size_t next_stop = 0;
  const auto& pieces = path_.pieces();
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const double n = std::max(2.0, std::ceil(pieces[p].length / step));
    if (static_cast<double>(s_.size()) + n > static_cast<double>(kMaxGridPoints)) {
      throw std::invalid_argument("time-optimal trajectory: more than 10^7 grid points (the path is " +
                                  std::to_string(path_.length()) + " rad long); use a larger step");
    }
    if (next_stop < path_.stops().size() && path_.stops()[next_stop] == pieces[p].start) {
      stop.back() = true;
      ++next_stop;
    }
    const auto count = static_cast<std::size_t>(n);
    for (std::size_t i = 1; i <= count; ++i) {
      s_.push_back(i == count ? pieces[p].start + pieces[p].length
                              : pieces[p].start + pieces[p].length * static_cast<double>(i) / n);
      piece_.push_back(p);
      stop.push_back(false);
    }
  }
  const std::size_t intervals = piece_.size();
  stop.back() = true;  // the end, at rest

  IntervalGeometry g;
  const auto geometry = [&](std::size_t k) {
    path_.evaluate(piece_[k], s_[k], g.q, g.dq0, g.ddq0);
    path_.evaluate(piece_[k], s_[k + 1], g.q, g.dq1, g.ddq1);
  };

  // Backward: u_max[k], the largest u at grid point k from which the rest can be run.
  std::vector<double> u_max(intervals + 1, 0.0);
  for (std::size_t k = intervals; k-- > 0;) {
    if (stop[k]) continue;  // 0 at a stop (and at the start, which begins at rest anyway)
    geometry(k);
    const double h = s_[k + 1] - s_[k];
    double lo = 0.0, hi = velocityBound(g.dq0, limits_.velocity);
    // Any u is reachable from within one interval at most this fast: the deceleration and
    // curvature limits bound it, and the velocity bound is finite (some |q'_j| >= 1/sqrt(n)).
    if (xRange(g, h, hi, u_max[k + 1], limits_).ok()) {
      u_max[k] = hi;
      continue;
    }
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (xRange(g, h, mid, u_max[k + 1], limits_).ok() ? lo : hi) = mid;
    }
    u_max[k] = lo;
  }

  // Forward: from rest, the largest x that keeps u within u_max.
  u_.assign(intervals + 1, 0.0);
  x_.assign(intervals, 0.0);
  times_.assign(intervals + 1, 0.0);
  for (std::size_t k = 0; k < intervals; ++k) {
    geometry(k);
    const double h = s_[k + 1] - s_[k];
    const XRange r = xRange(g, h, u_[k], u_max[k + 1], limits_);
    const double x = r.hi;
    u_[k + 1] = std::clamp(u_[k] + 2.0 * h * x, 0.0, u_max[k + 1]);
    x_[k] = (u_[k + 1] - u_[k]) / (2.0 * h);
    const double speeds = std::sqrt(u_[k]) + std::sqrt(u_[k + 1]);
    if (!(speeds > 0.0)) {
      // Limits so small that (ds/dt)^2 underflows (a URDF velocity of 1e-300): input, not a bug.
      throw std::invalid_argument("time-optimal trajectory: the speed profile stalls at s = " + std::to_string(s_[k]) +
                                  " rad (the joint limits are too small to time this path)");
    }
    times_[k + 1] = times_[k] + 2.0 * h / speeds;  // exact for a constant x
  }
}

void TimeOptimalTrajectory::sample(double t, TrajectoryPoint& out) const {
  const Eigen::Index n = limits_.velocity.size();
  out.velocity.setZero(n);
  out.acceleration.setZero(n);
  if (piece_.empty() || !(t > 0.0)) {
    out.position = path_.position(0.0);
    return;
  }
  if (t >= duration()) {
    out.position = path_.position(path_.length());
    return;
  }
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const auto k = static_cast<std::size_t>(it - times_.begin()) - 1;
  const double tau = t - times_[k], speed0 = std::sqrt(u_[k]);
  const double s = std::clamp(s_[k] + speed0 * tau + 0.5 * x_[k] * tau * tau, s_[k], s_[k + 1]);
  const double speed = std::max(0.0, speed0 + x_[k] * tau);
  Eigen::VectorXd dq(n), ddq(n);
  path_.evaluate(piece_[k], s, out.position, dq, ddq);
  out.velocity = dq * speed;
  out.acceleration = dq * x_[k] + ddq * (speed * speed);
}

}  // namespace safeplan::sim
