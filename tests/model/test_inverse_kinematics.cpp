// Damped least-squares inverse kinematics of the Baxter right arm.
#include <gtest/gtest.h>

#include <random>

#include "safeplan/model/inverse_kinematics.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

TEST(InverseKinematics, ReachesPosesOfRandomConfigurations) {
  const RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  const JointGroup group(model, "base", {"right_gripper"});
  GroupKinematics fk(model, group);
  std::mt19937_64 rng(31);
  int solved = 0;
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd truth = test::randomConfiguration(group, rng);
    fk.setConfiguration(truth);
    PoseGoal goal;
    goal.tip_link = model.linkIndex("right_gripper");
    goal.root_T_tip = fk.rootTLink(goal.tip_link);
    IkOptions options;
    options.seed = static_cast<std::uint64_t>(k);
    const auto q = solveIk(goal, fk, nullptr, options);
    if (!q) continue;
    ++solved;
    const auto [position, angle] = poseError(goal, q->data(), fk);
    EXPECT_LE(position, goal.position_tolerance);
    EXPECT_LE(angle, goal.orientation_tolerance);
    EXPECT_TRUE((q->array() >= group.lowerLimits().array()).all());
    EXPECT_TRUE((q->array() <= group.upperLimits().array()).all());
  }
  EXPECT_GE(solved, 48);  // every pose here is reachable by construction
}

TEST(InverseKinematics, APoseOutOfReachHasNoSolutionAndTheSeedIsDeterministic) {
  const RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  const JointGroup group(model, "base", {"right_gripper"});
  GroupKinematics fk(model, group);
  PoseGoal goal;
  goal.tip_link = model.linkIndex("right_gripper");
  goal.root_T_tip.translation() = Eigen::Vector3d(2.5, -0.3, 0.3);  // 2.4 m from the shoulder
  IkOptions options;
  options.restarts = 10;
  EXPECT_FALSE(solveIk(goal, fk, nullptr, options).has_value());

  goal.root_T_tip.translation() = Eigen::Vector3d(0.6359, -0.8309, 0.1945);  // neutral, any orientation?
  goal.orientation_tolerance = 3.2;  // position only
  const auto a = solveIk(goal, fk, nullptr, options);
  const auto b = solveIk(goal, fk, nullptr, options);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(*a, *b);
}

}  // namespace
}  // namespace safeplan
