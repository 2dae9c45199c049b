// State, segment and path costs (Eq. 3, 4, 7) on the Baxter right arm.
#include <gtest/gtest.h>

#include "safeplan/safety/path_cost.hpp"
#include "safeplan/model/self_collision.hpp"
#include "ball_scene.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

struct Scene2 {
  RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  JointGroup group{model, "base", {"right_gripper"}};
  std::vector<Obstacle> obstacles = test::ballAndHead(0.1, Eigen::Vector3d(0.9, -1.15, 0.2));
  DistanceEngine engine{model, group, obstacles, loadSelfCollisionExemptions(test::baxterExemptions(), model)};
  SegmentClearance clearance{engine};
  SegmentAwareness awareness{model, group, {{"alice", Eigen::Vector3d(1.25, -0.6, 0.72), Eigen::Vector3d(-1, 0, -0.2)}}};
  CostEvaluator evaluator{clearance, awareness};
};

Eigen::VectorXd q7(double s0, double s1, double e0, double e1, double w0, double w1, double w2) {
  Eigen::VectorXd q(7);
  q << s0, s1, e0, e1, w0, w1, w2;
  return q;
}

TEST(PathCost, SegmentsAreNoBetterThanTheirEndsAndThePathIsTheWorstOfItsSegments) {
  const Scene2 s;
  const auto ws = s.evaluator.makeWorkspace();
  const std::vector<Eigen::VectorXd> path = {q7(-0.3, -0.55, 0, 0.75, 0, 1.26, 0), q7(-0.1, -0.5, 0.1, 0.8, 0, 1.2, 0),
                                             q7(0.1, -0.45, 0.2, 0.9, 0.1, 1.1, 0.2), q7(0.3, -0.4, 0.2, 1.0, 0.1, 1.0, 0.3)};
  const PathCost c = s.evaluator.pathCost(path, *ws);
  ASSERT_TRUE(c.valid) << "segment " << c.first_invalid_segment << " collision "
                       << c.segments[static_cast<std::size_t>(std::max(0, c.first_invalid_segment))].clearance.collision;
  ASSERT_EQ(c.states.size(), 4u);
  ASSERT_EQ(c.segments.size(), 3u);
  double worst_clearance = 1e9, worst_deviation = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const Cost& seg = c.segments[i].cost;
    for (const Cost* end : {&c.states[i], &c.states[i + 1]}) {
      EXPECT_LE(seg.clearance.layer1, end->clearance.layer1 + 1e-12);  // a segment contains its ends
      EXPECT_GE(seg.awareness.layer1, end->awareness.layer1 - 1e-12);
    }
    worst_clearance = std::min(worst_clearance, seg.clearance.layer1);
    worst_deviation = std::max(worst_deviation, seg.awareness.layer1);
  }
  EXPECT_DOUBLE_EQ(c.total.clearance.layer1, worst_clearance);  // Eq. 7 with Eq. 6 as the worst
  EXPECT_DOUBLE_EQ(c.total.awareness.layer1, worst_deviation);
  EXPECT_EQ(c.total.segments, 3);
  EXPECT_GT(worst_deviation, 0.0);  // alice is within 2 m and does not look at every state
}

TEST(PathCost, ASegmentThroughAnObstacleMakesThePathInvalid) {
  const Scene2 s;
  // A small ball where the neutral pose puts the gripper: sweeping the shoulder from -0.6 to
  // 0.6 rad carries the gripper through it, while both ends are far from it.
  Obstacle ball;
  ball.name = "ball";
  ball.shape = Shape::sphere(0.05);
  ball.root_T_obstacle.translation() = Eigen::Vector3d(0.6359, -0.8309, 0.1945);
  const DistanceEngine engine(s.model, s.group, {ball}, loadSelfCollisionExemptions(test::baxterExemptions(), s.model));
  const SegmentClearance clearance(engine);
  const CostEvaluator evaluator(clearance, s.awareness);
  const auto ws = evaluator.makeWorkspace();
  const std::vector<Eigen::VectorXd> path = {q7(-0.7, -0.55, 0, 0.75, 0, 1.26, 0), q7(-0.6, -0.55, 0, 0.75, 0, 1.26, 0),
                                             q7(0.6, -0.55, 0, 0.75, 0, 1.26, 0)};
  const PathCost c = evaluator.pathCost(path, *ws);
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(c.first_invalid_segment, 1);
  EXPECT_TRUE(c.segments[0].valid);
  EXPECT_FALSE(c.segments[1].valid);
  EXPECT_TRUE(c.segments[1].clearance.collision);
  EXPECT_GT(c.states[1].clearance.layer1, 0.2);  // the ends themselves are clear
  EXPECT_GT(c.states[2].clearance.layer1, 0.2);
}

TEST(PathCost, OneWaypointHasNoSegment) {
  const Scene2 s;
  const auto ws = s.evaluator.makeWorkspace();
  const PathCost c = s.evaluator.pathCost({q7(0, -0.55, 0, 0.75, 0, 1.26, 0)}, *ws);
  EXPECT_TRUE(c.valid);
  EXPECT_TRUE(c.total.empty());
  EXPECT_THROW(s.evaluator.pathCost({Eigen::VectorXd::Zero(3)}, *ws), std::invalid_argument);
}

// Seen from the goal (the reversed path): the same worst values, but §5.1.5's layer 2
// follows the order of the segments.
TEST(PathCost, FromTheGoalLayer1IsTheSameAndLayer2FollowsTheReversedOrder) {
  const Scene2 s;
  const auto ws = s.evaluator.makeWorkspace();
  const std::vector<Eigen::VectorXd> path = {q7(-0.3, -0.55, 0, 0.75, 0, 1.26, 0), q7(-0.1, -0.5, 0.1, 0.8, 0, 1.2, 0),
                                             q7(0.1, -0.45, 0.2, 0.9, 0.1, 1.1, 0.2), q7(0.3, -0.4, 0.2, 1.0, 0.1, 1.0, 0.3)};
  const PathCost c = s.evaluator.pathCost(path, *ws);
  ASSERT_TRUE(c.valid);
  const Cost back = costFromGoal(c);
  EXPECT_EQ(back.segments, 3);
  EXPECT_DOUBLE_EQ(back.clearance.layer1, c.total.clearance.layer1);
  EXPECT_DOUBLE_EQ(back.awareness.layer1, c.total.awareness.layer1);
  // The same as scoring the reversed path from its own first waypoint.
  const PathCost reversed = s.evaluator.pathCost({path.rbegin(), path.rend()}, *ws);
  EXPECT_DOUBLE_EQ(back.clearance.layer1, reversed.total.clearance.layer1);

  // A path that starts next to an obstacle (0.05 m), gets away (0.2 m) and ends nearer
  // again (0.1 m): from the start it escapes to 0.2 m and then holds the worst after that,
  // 0.1 m; from the goal it escapes to 0.2 m and then meets the start's 0.05 m.
  PathCost synthetic;
  synthetic.valid = true;
  for (const double clearance : {0.05, 0.2, 0.1}) {
    SegmentCost seg;
    seg.valid = true;
    seg.cost = Cost::of(clearance, 0.3);
    synthetic.segments.push_back(seg);
    synthetic.total = extend(synthetic.total, seg.cost);
  }
  const Cost from_goal = costFromGoal(synthetic);
  EXPECT_DOUBLE_EQ(synthetic.total.clearance.layer1, 0.05);
  EXPECT_DOUBLE_EQ(from_goal.clearance.layer1, 0.05);
  EXPECT_DOUBLE_EQ(synthetic.total.clearance.layer2, 0.1);
  EXPECT_DOUBLE_EQ(from_goal.clearance.layer2, 0.05);
  EXPECT_TRUE(costFromGoal(PathCost{}).empty());
}

}  // namespace
}  // namespace safeplan
