// The trajectory that does not stop at every waypoint (issue 14): the blended curve stays
// within its deviation of the polyline and is C1, every joint stays within its velocity and
// acceleration limits, the motion starts and ends at rest on the path's ends, it is as fast
// as rest-to-rest where the two must agree (one segment; no blends) and faster where
// blending lets it keep moving.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "safeplan/model/blended_path.hpp"
#include "safeplan/sim/time_optimal_trajectory.hpp"
#include "trajectory_support.hpp"

namespace safeplan::sim {
namespace {

using test::baxterLikeLimits;
using test::randomPath;

// The distance from q to the polyline.
double distanceToPolyline(const Eigen::VectorXd& q, const std::vector<Eigen::VectorXd>& path) {
  double best = (q - path.front()).norm();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd d = path[i + 1] - path[i];
    const double t = std::clamp((q - path[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (q - (path[i] + t * d)).norm());
  }
  return best;
}

TEST(BlendedPath, StaysWithinItsDeviationOfThePolylineAndIsC1) {
  std::mt19937_64 rng(3);
  for (const double deviation : {0.02, 0.1, 0.5}) {
    const std::vector<Eigen::VectorXd> polyline = randomPath(rng, 7, 1.0);
    const BlendedPath path(polyline, deviation);
    EXPECT_TRUE(path.stops().empty()) << "random corners are never reversals";
    EXPECT_LE(path.length(), [&] {
      double l = 0.0;
      for (std::size_t i = 0; i + 1 < polyline.size(); ++i) l += (polyline[i + 1] - polyline[i]).norm();
      return l;
    }() + 1e-12) << "an arc is shorter than the corner it cuts";
    EXPECT_LT((path.position(0.0) - polyline.front()).norm(), 1e-12);
    EXPECT_LT((path.position(path.length()) - polyline.back()).norm(), 1e-12);
    // Each waypoint within the deviation of the curve, and the curve within it of the polyline.
    for (std::size_t i = 1; i + 1 < polyline.size(); ++i) {
      double nearest = 1e9;
      for (double s = 0.0; s <= path.length(); s += 1e-3) nearest = std::min(nearest, (path.position(s) - polyline[i]).norm());
      EXPECT_LE(nearest, deviation + 1e-3) << "waypoint " << i;
    }
    Eigen::VectorXd q, dq, ddq, q_before, dq_before, ddq_before;
    for (std::size_t p = 0; p < path.pieces().size(); ++p) {
      const auto& piece = path.pieces()[p];
      for (int i = 0; i <= 20; ++i) {
        const double s = piece.start + piece.length * i / 20.0;
        path.evaluate(p, s, q, dq, ddq);
        EXPECT_LE(distanceToPolyline(q, polyline), deviation + 1e-9);
        EXPECT_NEAR(dq.norm(), 1.0, 1e-9) << "arc-length parameterised";
        if (piece.arc) {
          EXPECT_NEAR(ddq.norm(), 1.0 / piece.radius, 1e-9);
          EXPECT_NEAR(ddq.dot(dq), 0.0, 1e-9);
        }
      }
      if (p > 0) {  // position and tangent continuous where two pieces meet
        path.evaluate(p - 1, piece.start, q_before, dq_before, ddq_before);
        path.evaluate(p, piece.start, q, dq, ddq);
        EXPECT_LT((q - q_before).norm(), 1e-9) << "piece " << p;
        EXPECT_LT((dq - dq_before).norm(), 1e-9) << "piece " << p;
      }
    }
  }
}

// A waypoint on a nearly straight line (a planner's states along one steering step lie on
// it up to rounding): the arc's radius is huge, l / tan(alpha / 2). Written from its centre,
// the arc cancelled that radius to nothing and the paper batch's run 144 commanded the arm to
// 10^7 rad; it must stay on the polyline and join its neighbours.
TEST(BlendedPath, ANearlyStraightWaypointKeepsTheArcOnThePolyline) {
  for (const double bend : {3e-9, 1e-8, 1e-6, 1e-4}) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(7), b = a, c = a;
    b[0] = 0.8;
    b[1] = 0.3;
    c[0] = 1.6;
    c[1] = 0.6;
    b[2] = bend;  // the angle at b is about 2.3 bend
    const std::vector<Eigen::VectorXd> polyline = {a, b, c};
    const BlendedPath path(polyline, 0.05);
    ASSERT_EQ(path.pieces().size(), 3u) << bend;
    EXPECT_TRUE(path.pieces()[1].arc);
    EXPECT_GT(path.pieces()[1].radius, 1e3) << bend;
    Eigen::VectorXd q, dq, ddq, q_before, dq_before, ddq_before;
    for (std::size_t p = 0; p < 3; ++p) {
      const auto& piece = path.pieces()[p];
      for (int i = 0; i <= 50; ++i) {
        path.evaluate(p, piece.start + piece.length * i / 50.0, q, dq, ddq);
        // An arc cuts its corner by about l alpha / 2 (here at most 0.43 x 2.3e-4 / 2).
        EXPECT_LE(distanceToPolyline(q, polyline), 1e-4) << bend;
        EXPECT_NEAR(dq.norm(), 1.0, 1e-9) << bend;
        EXPECT_LT((piece.pointAt(piece.length * i / 50.0) - q).norm(), 1e-15) << "one formula";
      }
      if (p > 0) {
        path.evaluate(p - 1, piece.start, q_before, dq_before, ddq_before);
        path.evaluate(p, piece.start, q, dq, ddq);
        EXPECT_LT((q - q_before).norm(), 1e-12) << "piece " << p << ", bend " << bend;
        EXPECT_LT((dq - dq_before).norm(), 1e-9) << "piece " << p << ", bend " << bend;
      }
    }
    EXPECT_LT((path.position(path.length()) - c).norm(), 1e-12) << bend;
    const TimeOptimalTrajectory trajectory(polyline, baxterLikeLimits());
    for (double t = 0.0; t <= trajectory.duration(); t += 1e-3) {
      EXPECT_LE(distanceToPolyline(trajectory.at(t).position, polyline), 1e-4) << "t = " << t << ", bend " << bend;
    }
  }
}

// The last three waypoints of that run's plan (the middle one halfway along the connection to
// the goal): acos of their directions' dot product, a rounding below 1, made an angle of
// about 1e-8 and a radius of 10^7 out of a straight line, and the target of one joint reached
// 1.8e7 rad.
TEST(BlendedPath, CollinearWaypointsOfARealPlanAreAStraightLine) {
  const std::vector<Eigen::VectorXd> polyline = [] {
    const double rows[3][7] = {
        {-1.1251505700562698, -0.8048852012562225, 0.4478112363972446, 2.0655004905704875, -0.8633802558216581,
         -0.8494861903253821, -1.8510026203922876},
        {-1.3159252850281349, -0.8273386006281113, 0.4947926181986223, 2.1757352452852436, -0.9500101279108291,
         -1.028233095162691, -2.114226310196144},
        {-1.5067, -0.849792, 0.541774, 2.28597, -1.03664, -1.20698, -2.37745}};
    std::vector<Eigen::VectorXd> out;
    for (const auto& r : rows) out.push_back(Eigen::Map<const Eigen::VectorXd>(r, 7));
    return out;
  }();
  const BlendedPath path(polyline, 0.05);
  for (const auto& piece : path.pieces()) EXPECT_FALSE(piece.arc) << "a straight line has nothing to blend";
  const TimeOptimalTrajectory trajectory(polyline, baxterLikeLimits());
  for (double t = 0.0; t <= trajectory.duration(); t += 1e-3) {
    EXPECT_LE(distanceToPolyline(trajectory.at(t).position, polyline), 1e-12) << "t = " << t;
  }
}

TEST(BlendedPath, AReversalOrNoDeviationIsAStopAndBadInputIsRefused) {
  const Eigen::VectorXd a = Eigen::VectorXd::Zero(2), b = (Eigen::VectorXd(2) << 1, 0).finished(),
                        c = (Eigen::VectorXd(2) << 1, 1).finished();
  const BlendedPath back({a, b, a}, 0.1);
  ASSERT_EQ(back.stops().size(), 1u);
  EXPECT_DOUBLE_EQ(back.stops()[0], 1.0);
  EXPECT_DOUBLE_EQ(back.length(), 2.0);
  const BlendedPath sharp({a, b, c}, 0.0);
  EXPECT_EQ(sharp.stops().size(), 1u);
  EXPECT_DOUBLE_EQ(sharp.length(), 2.0);
  const BlendedPath round({a, b, c}, 0.1);
  EXPECT_TRUE(round.stops().empty());
  EXPECT_LT(round.length(), 2.0);
  const BlendedPath repeated({a, a, b, b}, 0.1);
  EXPECT_EQ(repeated.pieces().size(), 1u);
  const BlendedPath still({a}, 0.1);
  EXPECT_EQ(still.length(), 0.0);
  EXPECT_THROW(BlendedPath({}, 0.1), std::invalid_argument);
  EXPECT_THROW(BlendedPath({a, b}, -1.0), std::invalid_argument);
  EXPECT_THROW(BlendedPath({a, Eigen::VectorXd::Zero(3)}, 0.1), std::invalid_argument);
}

// Samples a trajectory every dt and checks the limits, within `tolerance` (relative) for the
// grid's error on arcs (0.18 % at most on these paths at the default step).
void expectWithinLimits(const TimeOptimalTrajectory& traj, double dt, double tolerance) {
  const TrajectoryLimits& lim = traj.limits();
  TrajectoryPoint p;
  for (double t = 0.0; t <= traj.duration(); t += dt) {
    traj.sample(t, p);
    for (Eigen::Index j = 0; j < lim.velocity.size(); ++j) {
      ASSERT_LE(std::abs(p.velocity[j]), lim.velocity[j] * (1 + tolerance)) << "t=" << t << " joint " << j;
      ASSERT_LE(std::abs(p.acceleration[j]), lim.acceleration[j] * (1 + tolerance)) << "t=" << t << " joint " << j;
    }
  }
}

TEST(TimeOptimalTrajectory, EveryJointWithinItsLimitsFromRestToRest) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    const std::vector<Eigen::VectorXd> waypoints = randomPath(rng, 6, trial % 2 ? 0.1 : 1.5);
    const TimeOptimalTrajectory traj(waypoints, baxterLikeLimits());
    expectWithinLimits(traj, 1e-3, 0.005);
    const TrajectoryPoint start = traj.at(0.0), end = traj.at(traj.duration());
    EXPECT_LT((start.position - waypoints.front()).norm(), 1e-12);
    EXPECT_LT((end.position - waypoints.back()).norm(), 1e-9);
    EXPECT_EQ(start.velocity.norm(), 0.0);
    EXPECT_EQ(end.velocity.norm(), 0.0);
    EXPECT_LT(traj.at(traj.duration() - 1e-4).velocity.norm(), 0.01) << "it arrives, it does not crash into the end";
  }
}

// One straight segment: the time-optimal motion is the rest-to-rest trapezoid (or triangle),
// which Trajectory computes in closed form; likewise every segment when nothing is blended.
TEST(TimeOptimalTrajectory, AgreesWithRestToRestWhereNothingIsBlended) {
  std::mt19937_64 rng(7);
  const TrajectoryLimits lim = baxterLikeLimits();
  for (const double spread : {0.05, 2.0}) {
    const std::vector<Eigen::VectorXd> segment = randomPath(rng, 2, spread);
    EXPECT_NEAR(TimeOptimalTrajectory(segment, lim).duration(), Trajectory(segment, lim).duration(),
                2e-3 * Trajectory(segment, lim).duration());
  }
  const std::vector<Eigen::VectorXd> path = randomPath(rng, 6, 1.0);
  TimeOptimalOptions sharp;
  sharp.max_deviation = 0.0;
  const TimeOptimalTrajectory stopping(path, lim, sharp);
  EXPECT_EQ(stopping.path().stops().size(), 4u);
  EXPECT_NEAR(stopping.duration(), Trajectory(path, lim).duration(), 2e-3 * Trajectory(path, lim).duration());
  EXPECT_LT(stopping.at(Trajectory(path, lim).waypointTimes()[2]).velocity.norm(), 0.05)
      << "at rest at the second inner waypoint";
}

// A path of gentle turns: blending keeps the arm moving; the trajectory is much faster than
// stopping at each waypoint, and its velocity is continuous.
TEST(TimeOptimalTrajectory, FasterThanStoppingAtEveryWaypointAndSmooth) {
  std::vector<Eigen::VectorXd> path;
  for (int i = 0; i <= 8; ++i) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
    q[0] = 0.3 * i;
    q[1] = 0.1 * std::sin(i);
    q[3] = 0.05 * i;
    path.push_back(q);
  }
  const TrajectoryLimits lim = baxterLikeLimits();
  const TimeOptimalTrajectory blended(path, lim);
  const Trajectory stopping(path, lim);
  EXPECT_LT(blended.duration(), 0.6 * stopping.duration()) << blended.duration() << " s against " << stopping.duration();
  expectWithinLimits(blended, 1e-3, 0.005);
  TrajectoryPoint p, previous = blended.at(0.0);
  const double dt = 1e-3;
  for (double t = dt; t <= blended.duration(); t += dt) {
    blended.sample(t, p);
    for (Eigen::Index j = 0; j < 7; ++j) {
      ASSERT_LE(std::abs(p.velocity[j] - previous.velocity[j]), lim.acceleration[j] * dt * 1.05 + 1e-9) << "t=" << t;
    }
    previous = p;
  }
}

TEST(TimeOptimalTrajectory, BadArgumentsAreRefused) {
  const TrajectoryLimits lim = baxterLikeLimits();
  const std::vector<Eigen::VectorXd> path{Eigen::VectorXd::Zero(7), Eigen::VectorXd::Ones(7)};
  TimeOptimalOptions bad_step;
  bad_step.step = 0.0;
  EXPECT_THROW(TimeOptimalTrajectory(path, lim, bad_step), std::invalid_argument);
  EXPECT_THROW(TimeOptimalTrajectory({Eigen::VectorXd::Zero(3)}, lim), std::invalid_argument);
  TrajectoryLimits zero = lim;
  zero.acceleration[2] = 0.0;
  EXPECT_THROW(TimeOptimalTrajectory(path, zero), std::invalid_argument);
  TimeOptimalOptions fine;
  fine.step = 1e-9;
  EXPECT_THROW(TimeOptimalTrajectory(path, lim, fine), std::invalid_argument) << "10^7 grid points";
  const TimeOptimalTrajectory still({Eigen::VectorXd::Ones(7)}, lim);
  EXPECT_EQ(still.duration(), 0.0);
  EXPECT_EQ(still.at(1.0).position, Eigen::VectorXd::Ones(7));
}

}  // namespace
}  // namespace safeplan::sim
