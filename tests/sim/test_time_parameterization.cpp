// Time parameterization (issue 5): each joint within its velocity and acceleration limits,
// every joint arriving together at every waypoint, the motion on the straight segments,
// and no slower than the limits require.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "safeplan/sim/time_parameterization.hpp"
#include "trajectory_support.hpp"

namespace safeplan::sim {
namespace {

using test::baxterLikeLimits;
using test::randomPath;

TEST(TimeParameterization, StaysWithinEveryJointsLimits) {
  std::mt19937_64 rng(5);
  const TrajectoryLimits lim = baxterLikeLimits();
  for (int trial = 0; trial < 20; ++trial) {
    // Short and long segments: triangles and trapezoids both occur.
    const Trajectory traj(randomPath(rng, 6, trial % 2 ? 0.05 : 2.0), lim);
    TrajectoryPoint p;
    const double dt = 1e-4;
    Eigen::VectorXd previous_velocity = Eigen::VectorXd::Zero(7);
    for (double t = 0.0; t <= traj.duration(); t += dt) {
      traj.sample(t, p);
      for (int j = 0; j < 7; ++j) {
        ASSERT_LE(std::abs(p.velocity[j]), lim.velocity[j] * (1 + 1e-9)) << "t=" << t << " joint " << j;
        ASSERT_LE(std::abs(p.acceleration[j]), lim.acceleration[j] * (1 + 1e-9)) << "t=" << t << " joint " << j;
        // The velocity is continuous: its change over dt is bounded by the acceleration limit.
        ASSERT_LE(std::abs(p.velocity[j] - previous_velocity[j]), lim.acceleration[j] * dt * (1 + 1e-6) + 1e-12);
      }
      previous_velocity = p.velocity;
    }
  }
}

TEST(TimeParameterization, AllJointsArriveTogetherAtEveryWaypointAtRest) {
  std::mt19937_64 rng(6);
  const Trajectory traj(randomPath(rng, 8, 1.5), baxterLikeLimits());
  ASSERT_EQ(traj.waypointTimes().size(), 8u);
  EXPECT_EQ(traj.waypointTimes().front(), 0.0);
  for (std::size_t i = 0; i < 8; ++i) {
    const TrajectoryPoint p = traj.at(traj.waypointTimes()[i]);
    EXPECT_LT((p.position - traj.waypoints()[i]).lpNorm<Eigen::Infinity>(), 1e-12) << "waypoint " << i;
    EXPECT_LT(p.velocity.lpNorm<Eigen::Infinity>(), 1e-12) << "waypoint " << i;
  }
  EXPECT_DOUBLE_EQ(traj.duration(), traj.waypointTimes().back());
}

TEST(TimeParameterization, FollowsTheStraightSegments) {
  std::mt19937_64 rng(7);
  const Trajectory traj(randomPath(rng, 5, 1.5), baxterLikeLimits());
  for (std::size_t i = 0; i + 1 < 5; ++i) {
    const Eigen::VectorXd& a = traj.waypoints()[i];
    const Eigen::VectorXd d = traj.waypoints()[i + 1] - a;
    const double t0 = traj.waypointTimes()[i], t1 = traj.waypointTimes()[i + 1];
    for (int k = 1; k < 50; ++k) {
      const TrajectoryPoint p = traj.at(t0 + (t1 - t0) * k / 50.0);
      const double s = (p.position - a).dot(d) / d.squaredNorm();
      EXPECT_GT(s, 0.0);
      EXPECT_LT(s, 1.0);
      EXPECT_LT((p.position - (a + s * d)).norm(), 1e-12) << "off the segment " << i;
    }
  }
}

TEST(TimeParameterization, TheTightestJointMeetsItsLimit) {
  // A long move of one slow joint and a short one of a fast joint: the slow joint cruises at
  // its velocity limit, and the segment takes exactly 1/v + v/a of the path parameter.
  TrajectoryLimits lim = baxterLikeLimits();
  Eigen::VectorXd a = Eigen::VectorXd::Zero(7), b = a;
  b[1] = 2.0;   // 2 rad at 1.5 rad/s, 3 rad/s^2
  b[5] = 0.3;   // follows, well within its limits
  const Trajectory traj({a, b}, lim);
  EXPECT_NEAR(traj.duration(), 2.0 / 1.5 + 1.5 / 3.0, 1e-12);
  EXPECT_NEAR(traj.at(0.5 * traj.duration()).velocity[1], 1.5, 1e-12);
  EXPECT_NEAR(traj.at(0.1).acceleration[1], 3.0, 1e-12);
  // A short move never reaches the peak speed: a triangle, 2 sqrt(d / a).
  Eigen::VectorXd c = a;
  c[0] = 0.1;
  const Trajectory tri({a, c}, lim);
  EXPECT_NEAR(tri.duration(), 2.0 * std::sqrt(0.1 / 3.0), 1e-12);
  EXPECT_LT(tri.at(0.5 * tri.duration()).velocity[0], 1.5);
}

TEST(TimeParameterization, RepeatedWaypointsAndSinglePointsTakeNoTime) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(7), b = a;
  b[3] = 0.5;
  const Trajectory one({a}, baxterLikeLimits());
  EXPECT_EQ(one.duration(), 0.0);
  EXPECT_EQ(one.at(3.0).position, a);
  const Trajectory twice({a, a, b, b}, baxterLikeLimits());
  const Trajectory once({a, b}, baxterLikeLimits());
  EXPECT_DOUBLE_EQ(twice.duration(), once.duration());
  for (double t = 0; t < once.duration(); t += 0.01) {
    EXPECT_LT((twice.at(t).position - once.at(t).position).norm(), 1e-12) << t;
  }
  // Before the start and after the end: at rest on the end points.
  EXPECT_EQ(once.at(-1.0).position, a);
  EXPECT_EQ(once.at(once.duration() + 1.0).position, b);
  EXPECT_EQ(once.at(once.duration() + 1.0).velocity.norm(), 0.0);
}

TEST(TimeParameterization, RejectsBadInput) {
  const TrajectoryLimits lim = baxterLikeLimits();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  EXPECT_THROW(Trajectory({}, lim), std::invalid_argument);
  EXPECT_THROW(Trajectory({q, Eigen::VectorXd::Zero(6)}, lim), std::invalid_argument);
  TrajectoryLimits zero = lim;
  zero.acceleration[2] = 0.0;
  EXPECT_THROW(Trajectory({q}, zero), std::invalid_argument);
  TrajectoryLimits short_limits = lim;
  short_limits.velocity.resize(6);
  EXPECT_THROW(Trajectory({q}, short_limits), std::invalid_argument);
  Eigen::VectorXd nan = q;
  nan[0] = std::nan("");
  EXPECT_THROW(Trajectory({q, nan}, lim), std::invalid_argument);
}

}  // namespace
}  // namespace safeplan::sim
