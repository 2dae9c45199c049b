#pragma once
// A scene for the tests of what happens between a path's waypoints (shortening, blends).
#include <vector>

#include <Eigen/Core>

#include "safeplan/model/self_collision.hpp"
#include "safeplan/safety/path_cost.hpp"
#include "test_support.hpp"

namespace safeplan::test {

/// A ball of `radius` at `position` (root frame) and a person's head (a sphere of 0.11 m
/// at (1.25, -0.6, 0.72), the head category's weight).
inline std::vector<Obstacle> ballAndHead(double radius, const Eigen::Vector3d& position) {
  Obstacle ball;
  ball.name = "ball";
  ball.shape = Shape::sphere(radius);
  ball.root_T_obstacle.translation() = position;
  Obstacle head;
  head.name = "head";
  head.category = ObstacleCategory::HumanHead;
  head.weight = defaultWeight(head.category);
  head.shape = Shape::sphere(0.11);
  head.root_T_obstacle.translation() = Eigen::Vector3d(1.25, -0.6, 0.72);
  return {ball, head};
}

// Baxter's right arm, a person's head it should keep away from (and a viewer there), and a
// small ball where the neutral arm puts its gripper: sweeping the shoulder (right_s0) from
// -0.6 to 0.6 rad at the neutral pose carries the gripper through the ball.
struct BallScene {
  BaxterRightArm arm;
  std::vector<Obstacle> obstacles = ballAndHead(0.05, Eigen::Vector3d(0.6359, -0.8309, 0.1945));
  DistanceEngine engine{arm.model, arm.group, obstacles, arm.exemptions};
  SegmentClearance clearance{engine};
  SegmentAwareness awareness{arm.model, arm.group, {{"alice", Eigen::Vector3d(1.25, -0.6, 0.72), Eigen::Vector3d(-1, 0, -0.2)}}};
  CostEvaluator evaluator{clearance, awareness};
};

/// A right-arm configuration, group order.
inline Eigen::VectorXd q7(double s0, double s1, double e0, double e1, double w0, double w1, double w2) {
  Eigen::VectorXd q(7);
  q << s0, s1, e0, e1, w0, w1, w2;
  return q;
}

}  // namespace safeplan::test
