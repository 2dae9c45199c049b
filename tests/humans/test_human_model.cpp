// The human model (issue 3): parts, proportions, posture, gaze, awareness, timelines.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "safeplan/humans/awareness.hpp"
#include "safeplan/humans/human_model.hpp"
#include "safeplan/humans/skeleton.hpp"
#include "safeplan/humans/timeline.hpp"

namespace safeplan::humans {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMm = 1e-3;

HumanParameters person(double height = 1.80) {
  HumanParameters p;
  p.name = "alice";
  p.height = height;
  p.floor_z = -0.92;
  p.posture.feet = Eigen::Vector2d(1.5, -0.3);
  return p;
}

const Obstacle& find(const HumanModel& h, const std::string& part) {
  for (const Obstacle& o : h.parts()) {
    if (o.name == h.name() + "/" + part) return o;
  }
  throw std::runtime_error("no part " + part);
}

// The two ends of a capsule's segment (caps excluded), as shapes.hpp defines it.
std::pair<Eigen::Vector3d, Eigen::Vector3d> segment(const Obstacle& o) {
  const Eigen::Vector3d half = 0.5 * o.shape.length * o.root_T_obstacle.linear().col(2);
  return {o.root_T_obstacle.translation() - half, o.root_T_obstacle.translation() + half};
}
Eigen::Vector3d upperEnd(const Obstacle& o) {
  const auto [a, b] = segment(o);
  return a.z() > b.z() ? a : b;
}
Eigen::Vector3d lowerEnd(const Obstacle& o) {
  const auto [a, b] = segment(o);
  return a.z() > b.z() ? b : a;
}
// Highest point of a capsule or sphere (z).
double topZ(const Obstacle& o) {
  if (o.shape.type == ShapeType::Sphere) return o.root_T_obstacle.translation().z() + o.shape.radius;
  return upperEnd(o).z() + o.shape.radius;
}

TEST(HumanModel, TenPartsWithTheirCategoriesAndWeights) {
  const HumanModel h = buildHuman(person());
  const std::map<std::string, ObstacleCategory> expected = {
      {"head", ObstacleCategory::HumanHead},          {"torso", ObstacleCategory::HumanTorso},
      {"left_upper_arm", ObstacleCategory::HumanLimb}, {"left_lower_arm", ObstacleCategory::HumanLimb},
      {"right_upper_arm", ObstacleCategory::HumanLimb}, {"right_lower_arm", ObstacleCategory::HumanLimb},
      {"left_upper_leg", ObstacleCategory::HumanLimb}, {"left_lower_leg", ObstacleCategory::HumanLimb},
      {"right_upper_leg", ObstacleCategory::HumanLimb}, {"right_lower_leg", ObstacleCategory::HumanLimb}};
  ASSERT_EQ(h.parts().size(), expected.size());
  for (const auto& [name, category] : expected) {
    const Obstacle& o = find(h, name);
    EXPECT_EQ(o.category, category) << name;
    EXPECT_EQ(o.shape.type, name == "head" ? ShapeType::Sphere : ShapeType::Capsule) << name;
  }
  EXPECT_DOUBLE_EQ(find(h, "head").weight, 0.5);
  EXPECT_DOUBLE_EQ(find(h, "torso").weight, 0.6);
  EXPECT_DOUBLE_EQ(find(h, "left_lower_leg").weight, 0.8);
  EXPECT_EQ(h.frame(), "base");
}

TEST(HumanModel, ProportionsOfA180mPerson) {
  const double H = 1.80, floor = -0.92;
  const HumanModel h = buildHuman(person(H));
  // Winter fig. 4.1: shoulder 0.818 H, hip 0.530 H, knee 0.285 H, ankle 0.039 H.
  EXPECT_NEAR(upperEnd(find(h, "left_upper_arm")).z() - floor, 0.818 * H, kMm);
  EXPECT_NEAR(upperEnd(find(h, "right_upper_arm")).z() - floor, 0.818 * H, kMm);
  EXPECT_NEAR(upperEnd(find(h, "left_upper_leg")).z() - floor, 0.530 * H, kMm);
  EXPECT_NEAR(lowerEnd(find(h, "right_upper_leg")).z() - floor, 0.285 * H, kMm);
  EXPECT_NEAR(lowerEnd(find(h, "right_lower_leg")).z() - floor, 0.039 * H, kMm);
  EXPECT_NEAR(lowerEnd(find(h, "torso")).z() - floor, 0.530 * H, kMm);
  // Head: crown at H, chin at 0.870 H, centre at eye level (0.936 H) within 0.001 H.
  const Obstacle& head = find(h, "head");
  EXPECT_NEAR(head.root_T_obstacle.translation().z() - floor, 0.935 * H, kMm);
  EXPECT_NEAR(head.root_T_obstacle.translation().z() - floor, 0.936 * H, 0.001 * H + 1e-9);
  EXPECT_NEAR(topZ(head) - floor, H, kMm);
  EXPECT_NEAR(h.headCentre().z() - floor, 0.935 * H, kMm);
  // The torso's round top closes at the chin, where the head sphere begins.
  EXPECT_NEAR(topZ(find(h, "torso")) - floor, 0.870 * H, kMm);
  // Segment lengths: upper arm 0.186 H, forearm + hand 0.254 H (elbow to fingertip).
  const Obstacle& upper = find(h, "left_upper_arm");
  EXPECT_NEAR(upper.shape.length, 0.186 * H, kMm);
  const Obstacle& lower = find(h, "left_lower_arm");
  EXPECT_NEAR(lower.shape.length + lower.shape.radius, (0.146 + 0.108) * H, kMm);
  // Hanging arms' outer surfaces are the shoulder width (0.259 H) apart; hips 0.191 H.
  const double feet_y = -0.3;
  EXPECT_NEAR(upperEnd(find(h, "left_upper_arm")).y() - feet_y + upper.shape.radius, 0.259 * H / 2, kMm);
  EXPECT_NEAR(upperEnd(find(h, "right_upper_arm")).y() - feet_y - upper.shape.radius, -0.259 * H / 2, kMm);
  // Torso as broad as the hips (radius 0.191 H / 2); head radius half the head height.
  EXPECT_NEAR(find(h, "torso").shape.radius, 0.191 * H / 2, kMm);
  EXPECT_NEAR(head.shape.radius, 0.130 * H / 2, kMm);
  const Obstacle& thigh = find(h, "left_upper_leg");
  EXPECT_NEAR(upperEnd(thigh).y() - feet_y + thigh.shape.radius, 0.191 * H / 2, kMm);
}

TEST(HumanModel, ScalesWithHeight) {
  const HumanModel tall = buildHuman(person(2.0)), short_ = buildHuman(person(1.5));
  EXPECT_NEAR(topZ(find(tall, "head")) - topZ(find(short_, "head")), 0.5, 1e-9);
  EXPECT_NEAR(find(tall, "torso").shape.radius / find(short_, "torso").shape.radius, 2.0 / 1.5, 1e-9);
}

TEST(HumanModel, HeadingRotatesTheWholeBodyAboutTheFeet) {
  HumanParameters p = person();
  p.posture.left_arm.shoulder_flexion = 0.8;  // an asymmetric posture, so a mirror would show
  p.posture.right_arm.elbow_flexion = 1.2;
  p.posture.head_yaw = 0.4;
  const HumanModel facing_x = buildHuman(p);
  const double heading = 2.1;
  p.posture.heading = heading;
  const HumanModel turned = buildHuman(p);
  const Eigen::Vector3d feet(1.5, -0.3, -0.92);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ASSERT_EQ(facing_x.parts().size(), turned.parts().size());
  for (std::size_t i = 0; i < turned.parts().size(); ++i) {
    const Obstacle& a = facing_x.parts()[i];
    const Obstacle& b = turned.parts()[i];
    ASSERT_EQ(a.name, b.name);
    const Eigen::Vector3d expected = feet + R * (a.root_T_obstacle.translation() - feet);
    EXPECT_LT((b.root_T_obstacle.translation() - expected).norm(), 1e-9) << b.name;
    // The axis too (a capsule's local z), not only the centre.
    const Eigen::Vector3d axis = R * a.root_T_obstacle.linear().col(2);
    EXPECT_LT((b.root_T_obstacle.linear().col(2) - axis).norm(), 1e-9) << b.name;
  }
  EXPECT_LT((turned.gazeDirection() - R * facing_x.gazeDirection()).norm(), 1e-9);
}

TEST(HumanModel, HangingArmPointsDown) {
  const HumanModel h = buildHuman(person());
  for (const char* side : {"left", "right"}) {
    for (const char* segment_name : {"_upper_arm", "_lower_arm"}) {
      const Obstacle& o = find(h, std::string(side) + segment_name);
      const Eigen::Vector3d axis = upperEnd(o) - lowerEnd(o);
      EXPECT_LT((axis.normalized() - Eigen::Vector3d::UnitZ()).norm(), 1e-9) << side << segment_name;
    }
  }
}

TEST(HumanModel, ShoulderFlexionHalfPiPointsTheArmForward) {
  HumanParameters p = person();
  p.posture.heading = 0.7;
  p.posture.right_arm.shoulder_flexion = kPi / 2;
  const Skeleton s = skeletonOf(p);
  const Eigen::Vector3d forward(std::cos(0.7), std::sin(0.7), 0.0);
  const Eigen::Vector3d upper = (s.right_arm.elbow - s.right_arm.shoulder).normalized();
  const Eigen::Vector3d fore = (s.right_arm.fingertip - s.right_arm.elbow).normalized();
  EXPECT_LT((upper - forward).norm(), 1e-9);
  EXPECT_LT((fore - forward).norm(), 1e-9);
  // The parts follow the skeleton: the lower arm's far end is a radius short of the fingertip.
  const HumanModel h = buildHuman(p);
  const Obstacle& lower = find(h, "right_lower_arm");
  const auto [a, b] = segment(lower);
  const Eigen::Vector3d far_end = (a - s.right_arm.shoulder).norm() > (b - s.right_arm.shoulder).norm() ? a : b;
  EXPECT_LT((far_end + lower.shape.radius * forward - s.right_arm.fingertip).norm(), 1e-9);
  // The left arm still hangs.
  EXPECT_LT(((s.left_arm.elbow - s.left_arm.shoulder).normalized() + Eigen::Vector3d::UnitZ()).norm(), 1e-9);
}

TEST(HumanModel, AbductionRaisesEachArmAwayFromTheBody) {
  HumanParameters p = person();
  p.posture.left_arm.shoulder_abduction = kPi / 2;
  p.posture.right_arm.shoulder_abduction = kPi / 2;
  const Skeleton s = skeletonOf(p);
  EXPECT_LT(((s.left_arm.elbow - s.left_arm.shoulder).normalized() - Eigen::Vector3d::UnitY()).norm(), 1e-9);
  EXPECT_LT(((s.right_arm.elbow - s.right_arm.shoulder).normalized() + Eigen::Vector3d::UnitY()).norm(), 1e-9);
}

TEST(HumanModel, ElbowFlexionBendsTheForearmForward) {
  HumanParameters p = person();
  p.posture.left_arm.elbow_flexion = kPi / 2;
  const Skeleton s = skeletonOf(p);
  EXPECT_LT(((s.left_arm.wrist - s.left_arm.elbow).normalized() - Eigen::Vector3d::UnitX()).norm(), 1e-9);
  EXPECT_LT(((s.left_arm.elbow - s.left_arm.shoulder).normalized() + Eigen::Vector3d::UnitZ()).norm(), 1e-9);
}

TEST(Gaze, FollowsHeadingYawAndPitch) {
  HumanParameters p = person();
  EXPECT_LT((buildHuman(p).gazeDirection() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  p.posture.head_yaw = kPi / 2;
  EXPECT_LT((buildHuman(p).gazeDirection() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  p.posture.head_yaw = 0.3;
  p.posture.heading = 1.0;
  const Eigen::Vector3d turned(std::cos(1.3), std::sin(1.3), 0.0);
  EXPECT_LT((buildHuman(p).gazeDirection() - turned).norm(), 1e-12);
  p.posture.head_pitch = 0.5;  // looking down
  const Eigen::Vector3d gaze = buildHuman(p).gazeDirection();
  EXPECT_NEAR(gaze.z(), -std::sin(0.5), 1e-12);
  EXPECT_NEAR(gaze.norm(), 1.0, 1e-12);
  EXPECT_LT((gaze.head<2>().normalized() - turned.head<2>()).norm(), 1e-12);  // still turned by 1.3
}

TEST(HumanModel, ExplicitPartsKeepTheirDataAndGazeIsTheHeadX) {
  Obstacle box;
  box.name = "bob/body";
  box.category = ObstacleCategory::HumanTorso;
  box.weight = 0.6;
  box.shape = Shape::box(Eigen::Vector3d(0.3, 0.4, 0.6));
  Eigen::Isometry3d head = Eigen::Isometry3d::Identity();
  head.translation() = Eigen::Vector3d(1.0, 2.0, 0.7);
  head.linear() = Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const HumanModel h("bob", {box}, head);
  ASSERT_EQ(h.parts().size(), 1u);
  EXPECT_EQ(h.parts()[0].name, "bob/body");
  EXPECT_LT((h.headCentre() - Eigen::Vector3d(1.0, 2.0, 0.7)).norm(), 1e-12);
  EXPECT_LT((h.gazeDirection() + Eigen::Vector3d::UnitY()).norm(), 1e-12);

  Eigen::Isometry3d sheared = head;
  sheared.linear()(0, 1) += 0.2;
  EXPECT_THROW(HumanModel("bob", {box}, sheared), std::invalid_argument);
  Obstacle heavy = box;
  heavy.weight = 1.5;
  EXPECT_THROW(HumanModel("bob", {heavy}, head), std::invalid_argument);
  EXPECT_THROW(HumanModel("", {box}, head), std::invalid_argument);
}

TEST(Awareness, AngleBetweenGazeAndEndEffector) {
  const Eigen::Vector3d head(0.0, 0.0, 1.6), gaze = Eigen::Vector3d::UnitX();
  EXPECT_NEAR(awarenessDeviation(head, gaze, head + Eigen::Vector3d(1.0, 0.0, 0.0)), 0.0, 1e-12);
  EXPECT_NEAR(awarenessDeviation(head, gaze, head + Eigen::Vector3d(0.0, 1.0, 0.0)), kPi / 2, 1e-12);
  EXPECT_NEAR(awarenessDeviation(head, gaze, head + Eigen::Vector3d(0.0, 0.0, -0.5)), kPi / 2, 1e-12);
  EXPECT_NEAR(awarenessDeviation(head, gaze, head + Eigen::Vector3d(-1.0, 0.0, 0.0)), kPi, 1e-12);
  EXPECT_NEAR(awarenessDeviation(head, gaze, head + Eigen::Vector3d(1.0, 1.0, 0.0)), kPi / 4, 1e-12);
  // A gaze of any length gives the same angle.
  EXPECT_NEAR(awarenessDeviation(head, 3.0 * gaze, head + Eigen::Vector3d(1.0, 1.0, 0.0)), kPi / 4, 1e-12);
}

TEST(Awareness, FulfilledBeyondTheThresholdAndAtTheHead) {
  const Eigen::Vector3d head(0.0, 0.0, 1.6), gaze = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d behind = head + Eigen::Vector3d(-2.5, 0.0, 0.0);
  EXPECT_EQ(awarenessDeviation(head, gaze, behind), 0.0);               // default 2 m
  EXPECT_NEAR(awarenessDeviation(head, gaze, behind, 3.0), kPi, 1e-12);  // within 3 m
  EXPECT_NEAR(awarenessDeviation(head, gaze, head + Eigen::Vector3d(-1.99, 0.0, 0.0)), kPi, 1e-12);
  EXPECT_EQ(awarenessDeviation(head, gaze, head), 0.0);
  // Not only exactly at the head: a hair behind it is "at the head" too, not pi.
  EXPECT_EQ(awarenessDeviation(head, gaze, head + Eigen::Vector3d(-1e-13, 0.0, 0.0)), 0.0);
}

TEST(Awareness, AgreesWithThePlannersViewer) {
  HumanParameters p = person();
  p.posture.heading = 2.5;
  p.posture.head_pitch = 0.3;
  const HumanModel h = buildHuman(p);
  const Viewer v = viewerOf(h);
  EXPECT_EQ(v.name, "alice");
  EXPECT_LT((v.head - h.headCentre()).norm(), 1e-15);
  EXPECT_LT((v.gaze - h.gazeDirection()).norm(), 1e-15);
  const std::vector<HumanModel> humans = {h};
  ASSERT_EQ(viewersOf(humans).size(), 1u);
  for (const Eigen::Vector3d& ee : {Eigen::Vector3d(0.8, -0.2, 0.1), Eigen::Vector3d(0.5, 0.4, -0.3)}) {
    EXPECT_DOUBLE_EQ(awarenessDeviation(h, ee), gazeDeviation(v, ee, 2.0));
  }
}

TEST(Awareness, RejectsBadInput) {
  const Eigen::Vector3d head(0.0, 0.0, 1.6), ee(1.0, 0.0, 1.0);
  EXPECT_THROW(awarenessDeviation(head, Eigen::Vector3d::Zero(), ee), std::invalid_argument);
  EXPECT_THROW(awarenessDeviation(head, Eigen::Vector3d::UnitX(), ee, 0.0), std::invalid_argument);
  EXPECT_THROW(awarenessDeviation(head, Eigen::Vector3d::UnitX(), Eigen::Vector3d::Constant(std::nan(""))),
               std::invalid_argument);
}

TEST(Awareness, WorstOverTwoHumansIsTheLargest) {
  HumanParameters a = person(), b = person();
  a.name = "a";
  a.posture.feet = Eigen::Vector2d(1.0, 0.0);
  a.posture.heading = kPi;  // faces the robot (-x)
  b.name = "b";
  b.posture.feet = Eigen::Vector2d(1.0, 1.0);
  b.posture.heading = kPi / 2;  // faces +y, away from the point below
  const std::vector<HumanModel> humans = {buildHuman(a), buildHuman(b)};
  const Eigen::Vector3d ee = humans[0].headCentre() + Eigen::Vector3d(-0.8, 0.0, 0.0);  // straight ahead of a
  const double da = awarenessDeviation(humans[0], ee), db = awarenessDeviation(humans[1], ee);
  EXPECT_NEAR(da, 0.0, 1e-9);
  EXPECT_GT(db, kPi / 2);
  EXPECT_DOUBLE_EQ(worstAwarenessDeviation(humans, ee), db);
  EXPECT_DOUBLE_EQ(worstAwarenessDeviation(std::vector<HumanModel>{humans[1], humans[0]}, ee), db);
  EXPECT_EQ(worstAwarenessDeviation(std::vector<HumanModel>{}, ee), 0.0);
}

HumanPosture posture(double x, double heading, double flexion, double yaw, double pitch) {
  HumanPosture q;
  q.feet = Eigen::Vector2d(x, -x);
  q.heading = heading;
  q.left_arm.shoulder_flexion = flexion;
  q.right_arm.elbow_flexion = flexion;
  q.head_yaw = yaw;
  q.head_pitch = pitch;
  return q;
}

TEST(Timeline, InterpolatesLinearlyAtMidpoints) {
  const Timeline t(person(), {{0.0, posture(1.0, 0.0, 0.0, -0.4, 0.0)},
                              {2.0, posture(2.0, 1.0, 1.0, 0.4, 0.6)},
                              {3.0, posture(4.0, 1.0, 0.5, 0.0, 0.0)}});
  const HumanParameters mid = t.at(1.0);
  EXPECT_NEAR(mid.posture.feet.x(), 1.5, 1e-12);
  EXPECT_NEAR(mid.posture.feet.y(), -1.5, 1e-12);
  EXPECT_NEAR(mid.posture.heading, 0.5, 1e-12);
  EXPECT_NEAR(mid.posture.left_arm.shoulder_flexion, 0.5, 1e-12);
  EXPECT_NEAR(mid.posture.right_arm.elbow_flexion, 0.5, 1e-12);
  EXPECT_NEAR(mid.posture.head_yaw, 0.0, 1e-12);
  EXPECT_NEAR(mid.posture.head_pitch, 0.3, 1e-12);
  EXPECT_NEAR(t.at(2.5).posture.feet.x(), 3.0, 1e-12);
  EXPECT_NEAR(t.at(2.0).posture.feet.x(), 2.0, 1e-12);  // on a keyframe
  // What does not change comes from the person.
  EXPECT_EQ(mid.name, "alice");
  EXPECT_DOUBLE_EQ(mid.height, 1.80);
}

TEST(Timeline, ClampsBeforeTheFirstAndAfterTheLastKeyframe) {
  const Timeline t(person(), {{1.0, posture(1.0, 0.2, 0.0, 0.0, 0.0)}, {2.0, posture(2.0, 0.4, 1.0, 0.0, 0.0)}});
  EXPECT_NEAR(t.at(0.0).posture.feet.x(), 1.0, 1e-12);
  EXPECT_NEAR(t.at(-5.0).posture.heading, 0.2, 1e-12);
  EXPECT_NEAR(t.at(10.0).posture.feet.x(), 2.0, 1e-12);
  EXPECT_NEAR(t.at(10.0).posture.left_arm.shoulder_flexion, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.startTime(), 1.0);
  EXPECT_DOUBLE_EQ(t.endTime(), 2.0);
  const Timeline single(person(), {{0.0, posture(3.0, 0.0, 0.0, 0.0, 0.0)}});
  EXPECT_NEAR(single.at(7.0).posture.feet.x(), 3.0, 1e-12);
  EXPECT_THROW(t.at(std::nan("")), std::invalid_argument);
}

TEST(Timeline, HeadingTakesTheShorterArcAcrossPi) {
  // From 170 deg to -170 deg: through 180 deg (20 deg of turn), not through 0 (340 deg).
  const double from = 170.0 * kPi / 180.0, to = -170.0 * kPi / 180.0;
  const Timeline t(person(), {{0.0, posture(1.0, from, 0.0, 0.0, 0.0)}, {1.0, posture(1.0, to, 0.0, 0.0, 0.0)}});
  const double mid = t.at(0.5).posture.heading;
  EXPECT_NEAR(std::abs(mid), kPi, 1e-12);
  const double quarter = t.at(0.25).posture.heading;
  EXPECT_NEAR(quarter, 175.0 * kPi / 180.0, 1e-12);
  const double three_quarters = t.at(0.75).posture.heading;
  EXPECT_NEAR(three_quarters, -175.0 * kPi / 180.0, 1e-12);
  // And the other way round.
  const Timeline back(person(), {{0.0, posture(1.0, to, 0.0, 0.0, 0.0)}, {1.0, posture(1.0, from, 0.0, 0.0, 0.0)}});
  EXPECT_NEAR(back.at(0.25).posture.heading, -175.0 * kPi / 180.0, 1e-12);
}

TEST(Timeline, RejectsUnsortedOrInvalidKeyframes) {
  const HumanPosture q = posture(1.0, 0.0, 0.0, 0.0, 0.0);
  EXPECT_THROW(Timeline(person(), {{1.0, q}, {0.5, q}}), std::invalid_argument);
  EXPECT_THROW(Timeline(person(), {{1.0, q}, {1.0, q}}), std::invalid_argument);
  EXPECT_THROW(Timeline(person(), {}), std::invalid_argument);
  EXPECT_THROW(Timeline(person(), {{std::nan(""), q}}), std::invalid_argument);
  HumanPosture bad = q;
  bad.head_yaw = 2.0;
  EXPECT_THROW(Timeline(person(), {{0.0, q}, {1.0, bad}}), std::invalid_argument);
  EXPECT_NO_THROW(Timeline(person(), {{0.0, q}, {1.0, q}}));
}

TEST(HumanParameters, InvalidValuesAreRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto rejects = [](HumanParameters p) { EXPECT_THROW(buildHuman(p), std::invalid_argument); };
  HumanParameters p = person();
  p.height = 0.0;
  rejects(p);
  p.height = nan;
  rejects(p);
  p.height = 2.5;
  rejects(p);
  p = person();
  p.posture.heading = nan;
  rejects(p);
  p = person();
  p.posture.feet.x() = std::numeric_limits<double>::infinity();
  rejects(p);
  p = person();
  p.floor_z = nan;
  rejects(p);
  p = person();
  p.posture.left_arm.elbow_flexion = -0.1;
  rejects(p);
  p = person();
  p.posture.right_arm.shoulder_flexion = nan;
  rejects(p);
  p = person();
  p.posture.head_pitch = 2.0;
  rejects(p);
  p = person();
  p.name = "";
  rejects(p);
  p.name = "a/b";
  rejects(p);
  EXPECT_NO_THROW(buildHuman(person(1.0)));
  EXPECT_NO_THROW(buildHuman(person(2.2)));
}

TEST(HumanParameters, MessageNamesThePersonAndTheField) {
  HumanParameters p = person();
  p.height = 0.0;
  try {
    validate(p);
    FAIL() << "height 0 accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("alice"), std::string::npos) << what;
    EXPECT_NE(what.find("height"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace safeplan::humans
