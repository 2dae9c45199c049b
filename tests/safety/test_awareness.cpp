// Human awareness (paper §4.3): the gaze deviation of one viewer, the worst over viewers,
// and the worst along a segment at the end-effector resolution.
#include <gtest/gtest.h>

#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "safeplan/model/configuration.hpp"
#include "safeplan/safety/awareness.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(GazeDeviation, AngleBetweenGazeAndTheEndEffector) {
  const Viewer v{"alice", Eigen::Vector3d(1.0, 0.0, 0.6), Eigen::Vector3d(-1.0, 0.0, 0.0)};
  EXPECT_NEAR(gazeDeviation(v, Eigen::Vector3d(0.2, 0.0, 0.6), 2.0), 0.0, 1e-12);       // straight ahead
  EXPECT_NEAR(gazeDeviation(v, Eigen::Vector3d(1.0, 0.5, 0.6), 2.0), kPi / 2, 1e-12);   // to the side
  EXPECT_NEAR(gazeDeviation(v, Eigen::Vector3d(1.5, 0.0, 0.6), 2.0), kPi, 1e-12);       // behind
  EXPECT_NEAR(gazeDeviation(v, Eigen::Vector3d(0.5, 0.5, 0.6), 2.0), kPi / 4, 1e-12);
  EXPECT_EQ(gazeDeviation(v, Eigen::Vector3d(3.5, 0.0, 0.6), 2.0), 0.0);  // beyond the threshold: fulfilled
  EXPECT_EQ(gazeDeviation(v, v.head, 2.0), 0.0);
  const Viewer unnormalised{"bob", Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, -3.0)};
  EXPECT_NEAR(gazeDeviation(unnormalised, Eigen::Vector3d(0.0, 0.0, -1.0), 2.0), 0.0, 1e-12);
}

TEST(GazeDeviation, WorstOverViewers) {
  const std::vector<Viewer> viewers = {{"a", Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d(-1.0, 0.0, 0.0)},
                                       {"b", Eigen::Vector3d(0.0, 1.0, 0.0), Eigen::Vector3d(1.0, 0.0, 0.0)}};
  const Eigen::Vector3d ee(0.0, 0.0, 0.0);
  EXPECT_NEAR(worstGazeDeviation(viewers, ee, 2.0), kPi / 2, 1e-12);  // b sees it at 90 degrees
  EXPECT_EQ(worstGazeDeviation({}, ee, 2.0), 0.0);
}

struct RightArm {
  RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  JointGroup group{model, "base", {"right_gripper"}};
};

TEST(SegmentAwareness, WorstAlongTheSegmentAtTheResolution) {
  const RightArm b;
  const Viewer v{"alice", Eigen::Vector3d(1.2, -0.6, 0.7), Eigen::Vector3d(-1.0, 0.0, -0.2)};
  const SegmentAwareness awareness(b.model, b.group, {v}, {2.0, 0.02});
  GroupKinematics fk(b.model, b.group);
  std::mt19937_64 rng(21);
  const int tip = b.group.tipLinkIndices().front();
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd qa = test::randomConfiguration(b.group, rng);
    const Eigen::VectorXd qb = qa + 0.3 * (test::randomConfiguration(b.group, rng) - qa);
    const double worst = awareness.segment(qa.data(), qb.data(), fk);
    // The states segment() checks are at most `resolution` of end-effector travel apart.
    const std::size_t n = awareness.intervals(qa.data(), qb.data(), fk);
    double dense = 0.0, nearest = 1e9;
    Eigen::Vector3d previous = Eigen::Vector3d::Zero();
    for (int i = 0; i <= 1000; ++i) {
      const double t = i / 1000.0;
      const Eigen::VectorXd q = qa + t * (qb - qa);
      dense = std::max(dense, awareness.state(q.data(), fk));
      const Eigen::Vector3d ee = fk.rootTLink(tip).translation();
      nearest = std::min(nearest, (ee - v.head).norm());
      if (i > 0) {
        // Travel over 1/1000 of the segment is below the spacing of segment()'s states.
        ASSERT_LE((ee - previous).norm() * 1000.0 / static_cast<double>(n), 0.02 + 1e-9);
      }
      previous = ee;
    }
    // The deviation changes by at most (travel / distance to the head): states 2 cm apart
    // miss at most 1 cm / nearest of the worst angle.
    const double slack = 0.01 / nearest + 1e-3;
    EXPECT_NEAR(worst, dense, slack) << "segment " << k;
    EXPECT_GE(worst, awareness.state(qa.data(), fk));
    EXPECT_GE(worst, awareness.state(qb.data(), fk));
  }
}

// Both arms (tips right_gripper, left_gripper): the deviation is the worst over the tips.
// The viewer looks straight at the right gripper (the group's first tip), so an awareness
// of the first tip alone would be 0; the left gripper, off to the side, sets it.
TEST(SegmentAwareness, WithBothArmsTheWorstOfTheTwoGrippersCounts) {
  const RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  const JointGroup group(model, "base", {"right_gripper", "left_gripper"});
  ASSERT_EQ(group.dof(), 14u);
  const int right = group.tipLinkIndices()[0], left = group.tipLinkIndices()[1];
  Eigen::VectorXd qa(14), qb(14);
  qa << 0.3, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0, -0.3, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0;
  qb = qa;
  qb.tail(7) << 0.4, -0.3, -0.2, 1.1, -0.3, 0.9, -0.3;  // only the left arm moves
  GroupKinematics fk(model, group);
  fk.setConfiguration(qa.data());
  const Eigen::Vector3d right_a = fk.rootTLink(right).translation(), left_a = fk.rootTLink(left).translation();
  const Eigen::Vector3d head = right_a + Eigen::Vector3d(0.8, 0.0, 0.4);
  const Viewer v{"carol", head, right_a - head};  // watches the right gripper
  ASSERT_LT((left_a - head).norm(), 2.0);  // the left one is within the threshold too
  const SegmentAwareness awareness(model, group, {v}, {2.0, 0.02});

  EXPECT_NEAR(gazeDeviation(v, right_a, 2.0), 0.0, 1e-9);
  const double left_deviation = gazeDeviation(v, left_a, 2.0);
  ASSERT_GT(left_deviation, 0.5);
  EXPECT_DOUBLE_EQ(awareness.state(qa.data(), fk), left_deviation);

  // Along a segment on which only the left arm moves, the states are spaced by the left
  // gripper's travel, and the worst is the left gripper's worst.
  fk.setConfiguration(qb.data());
  const double left_travel = (fk.rootTLink(left).translation() - left_a).norm();
  ASSERT_GT(left_travel, 0.1);
  EXPECT_GE(static_cast<double>(awareness.intervals(qa.data(), qb.data(), fk)), left_travel / 0.02);
  double dense = 0.0, nearest = 1e9;
  for (int i = 0; i <= 1000; ++i) {
    const Eigen::VectorXd q = qa + (i / 1000.0) * (qb - qa);
    fk.setConfiguration(q.data());
    dense = std::max(dense, gazeDeviation(v, fk.rootTLink(left).translation(), 2.0));
    nearest = std::min(nearest, (fk.rootTLink(left).translation() - head).norm());
    EXPECT_NEAR(gazeDeviation(v, fk.rootTLink(right).translation(), 2.0), 0.0, 1e-9);
  }
  EXPECT_NEAR(awareness.segment(qa.data(), qb.data(), fk), dense, 0.01 / nearest + 1e-3);  // as above
  EXPECT_GT(awareness.segment(qa.data(), qb.data(), fk), 0.5);
}

// segment() leaves out the states a bound shows cannot raise the worst (issue 15): its result
// is still the worst of state() over the states i / n (i = 0 .. n, n from intervals(), the ends
// exactly), within 1e-12 (this test interpolates the states itself: an inlined interpolation
// may round differently here in the last bit, as it did in the sanitizer build), for one arm
// and for both, with viewers near, far and beyond
// the threshold, on whole random segments (where the worst often lies between the ends).
// Fails when the bound leaves out a state that raises the worst (its asin term dropped:
// checked).
TEST(SegmentAwareness, LeavingStatesOutGivesTheWorstOfEveryState) {
  const RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  std::mt19937_64 rng(15);
  for (const auto& tips : {std::vector<std::string>{"right_gripper"}, std::vector<std::string>{"right_gripper", "left_gripper"}}) {
    const JointGroup group(model, "base", tips);
    const std::vector<Viewer> viewers = {
        {"near", Eigen::Vector3d(0.9, -0.5, 0.5), Eigen::Vector3d(-1.0, 0.2, -0.3)},
        {"across", Eigen::Vector3d(1.1, 0.6, 0.6), Eigen::Vector3d(-1.0, -0.5, -0.2)},
        {"far", Eigen::Vector3d(2.6, -0.4, 0.6), Eigen::Vector3d(-1.0, 0.0, 0.0)}};
    const SegmentAwareness awareness(model, group, viewers, {1.5, 0.01});
    GroupKinematics fk(model, group);
    int interior = 0;
    for (int k = 0; k < 150; ++k) {
      const Eigen::VectorXd qa = test::randomConfiguration(group, rng);
      const Eigen::VectorXd qb = test::randomConfiguration(group, rng);
      const double worst = awareness.segment(qa.data(), qb.data(), fk);
      const std::size_t n = awareness.intervals(qa.data(), qb.data(), fk);
      const double ends = std::max(awareness.state(qa.data(), fk), awareness.state(qb.data(), fk));
      double every = ends;
      for (std::size_t i = 1; i < n; ++i) {
        Eigen::VectorXd q(qa.size());
        interpolate(qa.data(), qb.data(), static_cast<double>(i) / static_cast<double>(n), group.dof(), q.data());
        every = std::max(every, awareness.state(q.data(), fk));
      }
      ASSERT_NEAR(worst, every, 1e-12) << tips.size() << " tips, segment " << k << ", " << n << " intervals";
      interior += every > ends ? 1 : 0;
    }
    // The worst lies between the ends often enough for a state left out wrongly to show.
    EXPECT_GT(interior, 30) << tips.size();
  }
}

TEST(SegmentAwareness, NoViewerMeansNoDeviationAndBadOptionsAreRejected) {
  const RightArm b;
  const SegmentAwareness awareness(b.model, b.group, {});
  GroupKinematics fk(b.model, b.group);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  EXPECT_EQ(awareness.segment(q.data(), q.data(), fk), 0.0);
  EXPECT_THROW(SegmentAwareness(b.model, b.group, {}, {0.0, 0.02}), std::invalid_argument);
  EXPECT_THROW(SegmentAwareness(b.model, b.group, {}, {2.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(SegmentAwareness(b.model, b.group, {{"x", Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace safeplan
