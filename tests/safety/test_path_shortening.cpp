// Shortening a path without making it less safe (issue 14): what a user of plan() relies on.
// The shortened path keeps its start and goal, is shorter, and is never worse on layer 1 of
// either objective, as scored afresh by pathCost(); the same seed gives the same path.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "safeplan/model/self_collision.hpp"
#include "safeplan/safety/path_shortening.hpp"
#include "ball_scene.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

using test::q7;

// From s0 = -0.6 to s0 = 0.6 over the ball, the shoulder raised (s1 = -0.95) for the
// crossing, with a zigzag of the elbow and wrist a planner's path might have: each detour
// costs length and no clearance the crossing does not already cost.
std::vector<Eigen::VectorXd> wanderingPathOverTheBall() {
  std::vector<Eigen::VectorXd> path{q7(-0.6, -0.55, 0, 0.75, 0, 1.26, 0)};
  for (int i = 0; i <= 8; ++i) {
    const double s0 = -0.6 + 1.2 * i / 8.0;
    const double zig = (i % 2 == 0 ? 1.0 : -1.0) * 0.35;
    path.push_back(q7(s0, -0.95, zig, 0.75 + 0.5 * zig, -zig, 1.26, 2.0 * zig));
  }
  path.push_back(q7(0.6, -0.55, 0, 0.75, 0, 1.26, 0));
  return path;
}

TEST(PathShortening, ShorterWithTheSameEndsAndNeverLessSafeOnEitherObjective) {
  const test::BallScene s;
  const auto ws = s.evaluator.makeWorkspace();
  const std::vector<Eigen::VectorXd> path = wanderingPathOverTheBall();
  const PathCost cost = s.evaluator.pathCost(path, *ws);
  ASSERT_TRUE(cost.valid) << "segment " << cost.first_invalid_segment;
  // The straight way is through the ball: shortening must not take it.
  ASSERT_FALSE(s.evaluator.pathCost({path.front(), path.back()}, *ws).valid);

  ShorteningOptions options;
  options.attempts = 300;
  options.seed = 3;
  const ShorteningResult r = shortenPath(path, cost, s.evaluator, *ws, options);
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.front(), path.front());
  EXPECT_EQ(r.path.back(), path.back());
  EXPECT_LE(r.attempts, options.attempts);
  EXPECT_GT(r.accepted, 0u);
  EXPECT_DOUBLE_EQ(r.length, jointSpaceLength(r.path));
  EXPECT_LT(r.length, 0.25 * jointSpaceLength(path)) << "from " << jointSpaceLength(path) << " rad";

  // Scored afresh, with a workspace of its own.
  const auto fresh = s.evaluator.makeWorkspace();
  const PathCost after = s.evaluator.pathCost(r.path, *fresh);
  ASSERT_TRUE(after.valid);
  EXPECT_GE(after.total.clearance.layer1, cost.total.clearance.layer1);
  EXPECT_LE(after.total.awareness.layer1, cost.total.awareness.layer1);
  EXPECT_DOUBLE_EQ(after.total.clearance.layer1, r.cost.total.clearance.layer1);
  EXPECT_DOUBLE_EQ(after.total.awareness.layer1, r.cost.total.awareness.layer1);
}

// Every random choice comes from the seed: the same seed, the same path; the attempt budget
// ends the run wherever the machine is slow.
TEST(PathShortening, TheSameSeedGivesTheSamePath) {
  const test::BallScene s;
  const auto ws = s.evaluator.makeWorkspace();
  const std::vector<Eigen::VectorXd> path = wanderingPathOverTheBall();
  const PathCost cost = s.evaluator.pathCost(path, *ws);
  ASSERT_TRUE(cost.valid);
  ShorteningOptions options;
  options.attempts = 60;
  options.seed = 11;
  const ShorteningResult a = shortenPath(path, cost, s.evaluator, *ws, options);
  const ShorteningResult b = shortenPath(path, cost, s.evaluator, *ws, options);
  EXPECT_FALSE(a.clock_ended);
  EXPECT_EQ(a.attempts, 60u);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]) << "waypoint " << i;
  options.seed = 12;
  const ShorteningResult c = shortenPath(path, cost, s.evaluator, *ws, options);
  EXPECT_TRUE(c.path.size() != a.path.size() || c.path != a.path) << "another seed, the same draws";
}

// With no obstacle near the way, the straight line is as safe as anything: a path of many
// waypoints along a detour shortens to a few, close to the straight line's length.
TEST(PathShortening, AFreeDetourShortensToNearlyTheStraightLine) {
  const test::BallScene s;
  const auto ws = s.evaluator.makeWorkspace();
  // Behind the ball's reach: the shoulder swept from -1.0 to -0.6 rad, the elbow bent away.
  std::vector<Eigen::VectorXd> path;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  for (int i = 0; i <= 10; ++i) {
    const double t = i / 10.0;
    Eigen::VectorXd q = q7(-1.0 + 0.4 * t, -0.55, 0, 1.2, 0, 1.0, 0);
    if (i != 0 && i != 10) {
      for (Eigen::Index j = 1; j < 7; ++j) q[j] += jitter(rng);
    }
    path.push_back(q);
  }
  const PathCost cost = s.evaluator.pathCost(path, *ws);
  ASSERT_TRUE(cost.valid) << "segment " << cost.first_invalid_segment;
  const double straight = (path.back() - path.front()).norm();
  ShorteningOptions options;
  options.attempts = 400;
  const ShorteningResult r = shortenPath(path, cost, s.evaluator, *ws, options);
  EXPECT_LT(r.length, 1.1 * straight) << "straight " << straight << " rad, path " << jointSpaceLength(path) << " rad";
  EXPECT_LT(r.path.size(), path.size());
  EXPECT_GE(r.cost.total.clearance.layer1, cost.total.clearance.layer1);
  EXPECT_LE(r.cost.total.awareness.layer1, cost.total.awareness.layer1);
}

TEST(PathShortening, AStraightSegmentStaysAndBadArgumentsAreRefused) {
  const test::BallScene s;
  const auto ws = s.evaluator.makeWorkspace();
  const std::vector<Eigen::VectorXd> straight{q7(-1.0, -0.55, 0, 1.2, 0, 1.0, 0), q7(-0.8, -0.55, 0, 1.2, 0, 1.0, 0)};
  const PathCost cost = s.evaluator.pathCost(straight, *ws);
  ASSERT_TRUE(cost.valid);
  const ShorteningResult r = shortenPath(straight, cost, s.evaluator, *ws, ShorteningOptions{});
  EXPECT_EQ(r.path, straight);
  EXPECT_EQ(r.attempts, 0u);

  EXPECT_THROW(shortenPath({straight[0]}, s.evaluator.pathCost({straight[0]}, *ws), s.evaluator, *ws, {}),
               std::invalid_argument);
  const std::vector<Eigen::VectorXd> through{q7(-0.6, -0.55, 0, 0.75, 0, 1.26, 0), q7(0.6, -0.55, 0, 0.75, 0, 1.26, 0)};
  const PathCost invalid = s.evaluator.pathCost(through, *ws);
  ASSERT_FALSE(invalid.valid);
  EXPECT_THROW(shortenPath(through, invalid, s.evaluator, *ws, {}), std::invalid_argument);
  EXPECT_THROW(shortenPath(wanderingPathOverTheBall(), cost, s.evaluator, *ws, {}), std::invalid_argument)
      << "the cost of another path";
}

}  // namespace
}  // namespace safeplan
