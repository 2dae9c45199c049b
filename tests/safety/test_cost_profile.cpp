// The cost profile along a path (Fig. 16): s grows with the end effector's travel, the
// samples are at most the resolution apart, and the waypoints' values are their state costs.
#include <gtest/gtest.h>

#include "safeplan/model/kinematics.hpp"
#include "safeplan/safety/cost_profile.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

Eigen::VectorXd q7(double s0, double s1, double e0, double e1, double w0, double w1, double w2) {
  Eigen::VectorXd q(7);
  q << s0, s1, e0, e1, w0, w1, w2;
  return q;
}

struct ProfileScene {
  test::BaxterRightArm arm;
  SafetyModel model{arm.model,
                    arm.group,
                    [] {
                      Obstacle ball;
                      ball.name = "ball";
                      ball.shape = Shape::sphere(0.1);
                      ball.root_T_obstacle.translation() = Eigen::Vector3d(0.9, -1.15, 0.2);
                      return std::vector<Obstacle>{ball};
                    }(),
                    arm.exemptions,
                    {{"alice", Eigen::Vector3d(1.25, -0.6, 0.72), Eigen::Vector3d(-1, 0, -0.2)}}};
};

TEST(CostProfile, SamplesEveryWaypointAndAtMostTheResolutionApart) {
  const ProfileScene sc;
  const std::vector<Eigen::VectorXd> path = {q7(-0.3, -0.55, 0, 0.75, 0, 1.26, 0), q7(-0.1, -0.5, 0.1, 0.8, 0, 1.2, 0),
                                             q7(0.4, -0.3, 0.2, 1.1, 0.3, 0.9, 0.3)};
  const double resolution = 0.02;
  const auto profile = costProfile(sc.model, path, resolution);
  ASSERT_GT(profile.size(), path.size());
  EXPECT_EQ(profile.front().s, 0.0);
  for (std::size_t i = 1; i < profile.size(); ++i) {
    const double step = profile[i].s - profile[i - 1].s;
    EXPECT_GE(step, 0.0) << "sample " << i;
    EXPECT_LE(step, resolution + 1e-12) << "sample " << i;
  }
  // Every waypoint is a sample, with its own state cost (Eq. 3); find them in order.
  const auto ws = sc.model.evaluator().makeWorkspace();
  GroupKinematics fk(sc.arm.model, sc.arm.group, sc.model.engine().referenceConfiguration());
  const int tip = sc.arm.group.tipLinkIndices().front();
  std::size_t at = 0;
  double straight = 0.0;  // the tip's straight-line distances between waypoints: s is at least that
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (std::size_t w = 0; w < path.size(); ++w) {
    const Cost c = sc.model.evaluator().stateCost(path[w].data(), *ws);
    while (at < profile.size() &&
           !(profile[at].weighted_clearance == c.clearance.layer1 && profile[at].awareness == c.awareness.layer1)) {
      ++at;
    }
    ASSERT_LT(at, profile.size()) << "waypoint " << w << " is not in the profile";
    fk.setConfiguration(path[w].data());
    const Eigen::Vector3d p = fk.rootTLink(tip).translation();
    if (w > 0) straight += (p - previous).norm();
    previous = p;
    EXPECT_GE(profile[at].s, straight - 1e-12) << "waypoint " << w;
  }
  EXPECT_EQ(at, profile.size() - 1) << "the last sample is the last waypoint";
  EXPECT_GT(profile.back().s, 0.1);
  // The clearance varies along the path, and the ball is never touched.
  for (const ProfilePoint& p : profile) EXPECT_GT(p.weighted_clearance, 0.0);
  EXPECT_GT(profile.front().awareness, 0.0);  // alice, within 2 m, does not look at the gripper
}

// Both arms (two tips): the samples are spaced by whichever gripper moves, and s is the
// travel of the one that moves. A profile of the first tip alone would have no sample
// between the waypoints here and s = 0 throughout: the right arm holds still.
TEST(CostProfile, WithBothArmsTheMovingGripperSetsTheSpacingAndTheTravel) {
  const RobotModel robot = RobotModel::fromUrdfFile(test::baxterUrdf());
  const JointGroup group(robot, "base", {"right_gripper", "left_gripper"});
  const auto exemptions = loadSelfCollisionExemptions(test::baxterExemptions(), robot);
  ASSERT_EQ(group.dof(), 14u);
  const auto both = [&](const Eigen::VectorXd& right, const Eigen::VectorXd& left) {
    Eigen::VectorXd q(14);
    q << right, left;  // group order: the first tip's joints first
    return q;
  };
  const Eigen::VectorXd right = q7(0.3, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0);
  const std::vector<Eigen::VectorXd> path = {both(right, q7(-0.3, -0.55, 0, 0.75, 0, 1.26, 0)),
                                             both(right, q7(0.2, -0.3, -0.2, 1.1, -0.3, 0.9, -0.3))};
  GroupKinematics fk(robot, group);
  const int left_tip = group.tipLinkIndices()[1];
  fk.setConfiguration(path[0].data());
  // A viewer who looks straight at the (still) right gripper: the worst over the tips is the
  // left gripper's deviation.
  const Eigen::Vector3d right_tip = fk.rootTLink(group.tipLinkIndices()[0]).translation();
  const Eigen::Vector3d head = right_tip + Eigen::Vector3d(0.8, 0.0, 0.4);
  const SafetyModel model(robot, group, {}, exemptions, {{"carol", head, right_tip - head}});
  const double resolution = 0.02;
  const auto profile = costProfile(model, path, resolution);
  const Eigen::Vector3d a = fk.rootTLink(left_tip).translation();
  fk.setConfiguration(path[1].data());
  const double straight = (fk.rootTLink(left_tip).translation() - a).norm();
  ASSERT_GT(straight, 0.1);
  ASSERT_GE(profile.size(), static_cast<std::size_t>(straight / resolution) + 2);
  for (std::size_t i = 1; i < profile.size(); ++i) {
    const double step = profile[i].s - profile[i - 1].s;
    EXPECT_GE(step, 0.0) << "sample " << i;
    EXPECT_LE(step, resolution + 1e-12) << "sample " << i;
  }
  EXPECT_GE(profile.back().s, straight - 1e-12);
  // The awareness along the profile is the moving left gripper's.
  EXPECT_GT(profile.front().awareness, 0.1);
  EXPECT_NE(profile.front().awareness, profile.back().awareness);
}

TEST(CostProfile, OneWaypointIsOnePointAndBadInputIsRefused) {
  const ProfileScene sc;
  const auto one = costProfile(sc.model, {q7(0, -0.55, 0, 0.75, 0, 1.26, 0)}, 0.02);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one.front().s, 0.0);
  EXPECT_TRUE(costProfile(sc.model, {}, 0.02).empty());
  EXPECT_THROW(costProfile(sc.model, {q7(0, 0, 0, 0, 0, 0, 0)}, 0.0), std::invalid_argument);
  EXPECT_THROW(costProfile(sc.model, {Eigen::VectorXd::Zero(3)}, 0.02), std::invalid_argument);
}

}  // namespace
}  // namespace safeplan
