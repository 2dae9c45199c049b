// libFuzzer target: the blended path and the time-optimal trajectory (issue 14) on waypoints
// the input draws (on a grid of 0.01 rad, ten times the default, for speed), including the
// nearly straight and nearly reversing corners a planner's states make (a straight waypoint once made an arc of radius 10^7 that sent a simulated
// joint to 1.8e7 rad). Not a reader: the finding is a property broken, thrown as
// std::logic_error. Input: byte 0 the number of waypoints (2-10), byte 1 the deviation, then per
// waypoint a kind byte and its data: a point in [-1.6, 1.6]^7 (7 int16), or the previous
// segment continued by a factor (collinear up to rounding), or reversed, or a repeat.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fuzz_support.hpp"
#include "safeplan/model/blended_path.hpp"
#include "safeplan/sim/time_optimal_trajectory.hpp"

namespace {

constexpr int kDof = 7;

struct Reader {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  bool more() const { return at < size; }
  std::uint8_t byte() { return at < size ? data[at++] : 0; }
  double coordinate() {
    std::int16_t v = 0;
    const std::uint8_t lo = byte(), hi = byte();
    const std::uint16_t u = static_cast<std::uint16_t>(lo | (hi << 8));
    std::memcpy(&v, &u, sizeof v);
    return v / 20000.0;
  }
};

double distanceToPolyline(const Eigen::VectorXd& q, const std::vector<Eigen::VectorXd>& path) {
  double best = (q - path.front()).norm();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd d = path[i + 1] - path[i];
    if (d.squaredNorm() == 0.0) continue;
    const double t = std::clamp((q - path[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (q - (path[i] + t * d)).norm());
  }
  return best;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::logic_error("fuzz_trajectory: " + what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in{data, size};
  const int n = 2 + in.byte() % 9;
  const double deviation = 0.5 * in.byte() / 255.0;
  std::vector<Eigen::VectorXd> path;
  for (int i = 0; i < n; ++i) {
    const std::uint8_t kind = in.byte();
    Eigen::VectorXd q(kDof);
    if (path.size() >= 2 && kind % 4 == 1) {  // the last segment continued (or cut short)
      q = path.back() + (path.back() - path[path.size() - 2]) * (in.byte() / 64.0);
    } else if (path.size() >= 2 && kind % 4 == 2) {  // back along it
      q = path.back() - (path.back() - path[path.size() - 2]) * (in.byte() / 64.0);
    } else if (!path.empty() && kind % 4 == 3) {  // a repeat
      q = path.back();
    } else {
      for (int j = 0; j < kDof; ++j) q[j] = in.coordinate();
    }
    // Within a box of joint-limit size, as a real path is: a continuation factor of up to 4
    // per waypoint would otherwise grow paths to 10^4 rad, slow only through their length.
    path.push_back(q.cwiseMax(-3.2).cwiseMin(3.2));
  }
  safeplan::sim::TrajectoryLimits limits{Eigen::VectorXd::Constant(kDof, 1.5), Eigen::VectorXd::Constant(kDof, 3.0)};
  return safeplan::fuzz::expectOnlyInputErrors([&] {
    const safeplan::BlendedPath blended(path, deviation);
    require((blended.position(0.0) - path.front()).norm() < 1e-9, "the curve does not start at the first waypoint");
    require((blended.position(blended.length()) - path.back()).norm() < 1e-9, "the curve does not end at the last");
    for (int k = 0; k <= 64; ++k) {
      const Eigen::VectorXd q = blended.position(blended.length() * k / 64.0);
      require(q.allFinite() && distanceToPolyline(q, path) <= deviation + 1e-6,
              "a point of the curve is " + std::to_string(distanceToPolyline(q, path)) + " rad from the polyline");
    }
    const safeplan::sim::TimeOptimalTrajectory trajectory(path, limits, {deviation, 1e-2});
    require(std::isfinite(trajectory.duration()) && trajectory.duration() >= 0.0, "the duration is not finite");
    safeplan::sim::TrajectoryPoint p;
    for (int k = 0; k <= 64; ++k) {
      trajectory.sample(trajectory.duration() * k / 64.0, p);
      require(p.position.allFinite() && distanceToPolyline(p.position, path) <= deviation + 1e-6,
              "the trajectory leaves the polyline by " + std::to_string(distanceToPolyline(p.position, path)) + " rad");
      require((p.velocity.cwiseAbs().array() <= limits.velocity.array() * 1.01).all(), "a velocity beyond its limit");
    }
  });
}
