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
