#pragma once
// Limits and random paths for the tests of the time parameterisations.
#include <random>
#include <vector>

#include <Eigen/Core>

#include "safeplan/sim/time_parameterization.hpp"

namespace safeplan::sim::test {

/// Baxter-like joint limits: 1.5 rad/s at the shoulder and elbow, 4 at the wrist, twice that
/// per second as acceleration.
inline TrajectoryLimits baxterLikeLimits() {
  TrajectoryLimits l;
  l.velocity = (Eigen::VectorXd(7) << 1.5, 1.5, 1.5, 1.5, 4.0, 4.0, 4.0).finished();
  l.acceleration = 2.0 * l.velocity;
  return l;
}

/// `waypoints` random 7-joint configurations, each value uniform in [-spread, spread].
inline std::vector<Eigen::VectorXd> randomPath(std::mt19937_64& rng, int waypoints, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<Eigen::VectorXd> path;
  for (int i = 0; i < waypoints; ++i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = u(rng);
    path.push_back(q);
  }
  return path;
}

}  // namespace safeplan::sim::test
