// Forward kinematics of the project's Baxter model against the reference values of
// shared/reference/baxter/FACTS.md §5-6 (computed from the upstream baxter.urdf and
// cross-checked there with kdl_parser + orocos-KDL). Both FK paths are checked:
// RobotModel::computeLinkPoses (all joints) and GroupKinematics (right-arm group).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/model/robot_model.hpp"

namespace safeplan {
namespace {

constexpr double kTol = 1e-4;  // FACTS gives 4 decimals

// FACTS.md describes Rethink's URDF, whose kinematics and primitives baxter_primitive.urdf keeps
// (baxter.urdf adds the gripper: its tool frame lies further out, see CompleteModel below).
const std::string kUrdf = SAFEPLAN_SOURCE_DIR "/scenarios/robots/baxter/baxter_primitive.urdf";
const std::array<const char*, 7> kRightJoints = {"right_s0", "right_s1", "right_e0", "right_e1",
                                                 "right_w0", "right_w1", "right_w2"};
const std::array<const char*, 7> kLeftJoints = {"left_s0", "left_s1", "left_e0", "left_e1",
                                                "left_w0", "left_w1", "left_w2"};

using Arm = std::array<double, 7>;

// FACTS §5 (order s0, s1, e0, e1, w0, w1, w2).
const Arm kZero = {0, 0, 0, 0, 0, 0, 0};
const Arm kNeutral = {0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0};
const Arm kUntuckRight = {0.08, -1.0, 1.19, 1.94, -0.67, 1.03, 0.50};
const Arm kTuckRight = {1.0, -2.07, -3.0, 2.55, -0.0, 0.01, 0.0};

// FACTS §6: right_hand position, right_gripper position, quaternion (x, y, z, w).
struct PoseFact {
  const char* name;
  Arm right;
  Eigen::Vector3d hand;
  Eigen::Vector3d gripper;
  Eigen::Vector4d quat_xyzw;
};

const std::vector<PoseFact>& poseFacts() {
  static const std::vector<PoseFact> facts = {
      {"zero", kZero, {0.7975, -0.9925, 0.3210}, {0.8151, -1.0101, 0.3210}, {0.2706, 0.6533, -0.2706, 0.6533}},
      {"neutral", kNeutral, {0.6339, -0.8289, 0.2194}, {0.6359, -0.8309, 0.1945}, {0.3821, 0.9225, -0.0212, 0.0512}},
      {"untuck", kUntuckRight, {0.5712, -0.1808, 0.2712}, {0.5726, -0.1812, 0.2462},
       {-0.1408, 0.9896, -0.0117, 0.0255}},
      {"tuck", kTuckRight, {-0.1254, -0.3574, 0.0864}, {-0.1269, -0.3597, 0.0616}, {0.9844, 0.1670, -0.0369, 0.0406}},
  };
  return facts;
}

class BaxterFk : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new RobotModel(RobotModel::fromUrdfFile(kUrdf));
    right_ = new JointGroup(*model_, "base", {"right_gripper"});
    left_ = new JointGroup(*model_, "base", {"left_gripper"});
  }
  static void TearDownTestSuite() {
    delete left_;
    delete right_;
    delete model_;
    left_ = nullptr;
    right_ = nullptr;
    model_ = nullptr;
  }

  static const RobotModel& model() { return *model_; }
  static const JointGroup& right() { return *right_; }
  static const JointGroup& left() { return *left_; }

  static int link(const std::string& name) {
    const int i = model().linkIndex(name);
    EXPECT_GE(i, 0) << "link " << name << " missing";
    return i;
  }

  // Full model configuration: the listed arm values, every other joint 0.
  static Eigen::VectorXd full(const Arm* right_arm, const Arm* left_arm) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model().joints().size()));
    for (std::size_t i = 0; i < 7; ++i) {
      if (right_arm) v[model().jointIndex(kRightJoints[i])] = (*right_arm)[i];
      if (left_arm) v[model().jointIndex(kLeftJoints[i])] = (*left_arm)[i];
    }
    return v;
  }

  static void expectQuatUpToSign(const Eigen::Matrix3d& r, const Eigen::Vector4d& ref_xyzw, const std::string& what) {
    const Eigen::Quaterniond q(r);
    const Eigen::Vector4d v(q.x(), q.y(), q.z(), q.w());
    const double err = std::min((v - ref_xyzw).cwiseAbs().maxCoeff(), (v + ref_xyzw).cwiseAbs().maxCoeff());
    EXPECT_LT(err, kTol) << what << ": quaternion (x,y,z,w) = " << v.transpose() << ", expected ±"
                         << ref_xyzw.transpose();
  }

  static void expectNear(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tol,
                         const std::string& what) {
    EXPECT_LT((got - want).cwiseAbs().maxCoeff(), tol) << what << ": got " << got.transpose() << ", expected "
                                                       << want.transpose();
  }

  // The right-arm facts for one set of link poses.
  static void expectRightFacts(const std::vector<Eigen::Isometry3d>& poses, const PoseFact& f,
                               const std::string& via) {
    const std::string tag = std::string(f.name) + " via " + via;
    const auto& hand = poses[static_cast<std::size_t>(link("right_hand"))];
    const auto& grip = poses[static_cast<std::size_t>(link("right_gripper"))];
    expectNear(hand.translation(), f.hand, kTol, tag + " right_hand position");
    expectNear(grip.translation(), f.gripper, kTol, tag + " right_gripper position");
    expectQuatUpToSign(hand.linear(), f.quat_xyzw, tag + " right_hand");
    expectQuatUpToSign(grip.linear(), f.quat_xyzw, tag + " right_gripper");
  }

  static RobotModel* model_;
  static JointGroup* right_;
  static JointGroup* left_;
};

RobotModel* BaxterFk::model_ = nullptr;
JointGroup* BaxterFk::right_ = nullptr;
JointGroup* BaxterFk::left_ = nullptr;

TEST_F(BaxterFk, ModelStructureMatchesFacts) {
  // FACTS §0: 15 revolute joints (7 per arm + head_pan) and root link `base`.
  EXPECT_EQ(model().rootLink(), "base");
  EXPECT_EQ(model().joints().size(), 15u);
  ASSERT_EQ(right().dof(), 7u);
  ASSERT_EQ(left().dof(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(right().jointNames()[i], kRightJoints[i]);
    EXPECT_EQ(left().jointNames()[i], kLeftJoints[i]);
  }
}

TEST_F(BaxterFk, JointLimitsMatchFacts) {
  const Arm lower = {-1.70167993878, -2.147, -3.05417993878, -0.05, -3.059, -1.57079632679, -3.059};
  const Arm upper = {1.70167993878, 1.047, 3.05417993878, 2.618, 3.059, 2.094, 3.059};
  for (std::size_t i = 0; i < 7; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    EXPECT_DOUBLE_EQ(right().lowerLimits()[e], lower[i]) << kRightJoints[i];
    EXPECT_DOUBLE_EQ(right().upperLimits()[e], upper[i]) << kRightJoints[i];
    EXPECT_DOUBLE_EQ(left().lowerLimits()[e], lower[i]) << kLeftJoints[i];
    EXPECT_DOUBLE_EQ(left().upperLimits()[e], upper[i]) << kLeftJoints[i];
  }
  // FACTS §5: all standard configurations are within the limits.
  for (const auto& f : poseFacts()) {
    for (std::size_t i = 0; i < 7; ++i) {
      const auto e = static_cast<Eigen::Index>(i);
      EXPECT_GE(f.right[i], lower[i]) << f.name << " " << kRightJoints[i];
      EXPECT_LE(f.right[i], upper[i]) << f.name << " " << kRightJoints[i];
      EXPECT_GE(f.right[i], right().lowerLimits()[e]);
      EXPECT_LE(f.right[i], right().upperLimits()[e]);
    }
  }
}

TEST_F(BaxterFk, RightArmPosesViaComputeLinkPoses) {
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& f : poseFacts()) {
    model().computeLinkPoses(full(&f.right, nullptr), poses);
    ASSERT_EQ(poses.size(), model().links().size());
    expectRightFacts(poses, f, "computeLinkPoses");
  }
}

TEST_F(BaxterFk, RightArmPosesViaGroupKinematics) {
  GroupKinematics kin(model(), right());
  // Visit the poses twice, in both orders, so that no state carries over between calls.
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < poseFacts().size(); ++k) {
      const auto& f = poseFacts()[pass == 0 ? k : poseFacts().size() - 1 - k];
      kin.setConfiguration(f.right.data());
      expectRightFacts(kin.rootTLinks(), f, "GroupKinematics");
    }
  }
}

TEST_F(BaxterFk, RightGripperSixDecimals) {
  // FACTS §6 gives the right_gripper at zero and neutral with 6 decimals.
  GroupKinematics kin(model(), right());
  kin.setConfiguration(kZero.data());
  expectNear(kin.rootTLink(link("right_gripper")).translation(), {0.815139, -1.010142, 0.320976}, 1e-6,
             "zero right_gripper (6 decimals)");
  kin.setConfiguration(kNeutral.data());
  expectNear(kin.rootTLink(link("right_gripper")).translation(), {0.635883, -0.830885, 0.194505}, 1e-6,
             "neutral right_gripper (6 decimals)");
}

TEST_F(BaxterFk, RightGripperRotationMatrices) {
  GroupKinematics kin(model(), right());
  Eigen::Matrix3d zero, neutral;
  zero << 0, 0.7071, 0.7071, 0, 0.7071, -0.7071, -1, 0, 0;
  neutral << -0.7028, 0.7071, 0.0782, 0.7028, 0.7071, -0.0782, -0.1106, 0, -0.9939;
  kin.setConfiguration(kZero.data());
  EXPECT_LT((kin.rootTLink(link("right_gripper")).linear() - zero).cwiseAbs().maxCoeff(), kTol)
      << kin.rootTLink(link("right_gripper")).linear();
  kin.setConfiguration(kNeutral.data());
  EXPECT_LT((kin.rootTLink(link("right_gripper")).linear() - neutral).cwiseAbs().maxCoeff(), kTol)
      << kin.rootTLink(link("right_gripper")).linear();
}

TEST_F(BaxterFk, LeftGripperZeroAndNeutral) {
  // FACTS §6: the left gripper mirrors the right in y; the left neutral uses the same values.
  std::vector<Eigen::Isometry3d> poses;
  GroupKinematics kin(model(), left());
  const int lg = link("left_gripper");
  struct {
    const char* name;
    const Arm* arm;
    Eigen::Vector3d want;
  } cases[] = {{"zero", &kZero, {0.8151, 1.0101, 0.3210}}, {"neutral", &kNeutral, {0.6359, 0.8309, 0.1945}}};
  for (const auto& c : cases) {
    model().computeLinkPoses(full(nullptr, c.arm), poses);
    expectNear(poses[static_cast<std::size_t>(lg)].translation(), c.want, kTol,
               std::string(c.name) + " left_gripper via computeLinkPoses");
    kin.setConfiguration(c.arm->data());
    expectNear(kin.rootTLink(lg).translation(), c.want, kTol, std::string(c.name) + " left_gripper via GroupKinematics");
    // Mirror: the left gripper position is the right one with y negated.
    model().computeLinkPoses(full(c.arm, nullptr), poses);
    Eigen::Vector3d mirrored = poses[static_cast<std::size_t>(link("right_gripper"))].translation();
    mirrored.y() = -mirrored.y();
    expectNear(kin.rootTLink(lg).translation(), mirrored, 1e-6, std::string(c.name) + " left/right mirror");
  }
}

TEST_F(BaxterFk, JointFrameOriginsAtZero) {
  struct Row {
    const char* frame;
    Eigen::Vector3d position;
    bool has_axis;
    Eigen::Vector3d axis;
  };
  const std::vector<Row> rows = {
      {"right_arm_mount", {0.0246, -0.2196, 0.1186}, false, Eigen::Vector3d::Zero()},
      {"right_upper_shoulder", {0.0640, -0.2590, 0.1296}, true, {0, 0, 1}},
      {"right_lower_shoulder", {0.1128, -0.3078, 0.4000}, true, {0.7071, 0.7071, 0}},
      {"right_upper_elbow", {0.1849, -0.3799, 0.4000}, true, {0.7071, -0.7071, 0}},
      {"right_lower_elbow", {0.3705, -0.5655, 0.3310}, true, {0.7071, 0.7071, 0}},
      {"right_upper_forearm", {0.4437, -0.6388, 0.3310}, true, {0.7071, -0.7071, 0}},
      {"right_lower_forearm", {0.6352, -0.8302, 0.3210}, true, {0.7071, 0.7071, 0}},
      {"right_wrist", {0.7172, -0.9122, 0.3210}, true, {0.7071, -0.7071, 0}},
      {"right_hand", {0.7975, -0.9925, 0.3210}, false, Eigen::Vector3d::Zero()},
      {"right_gripper", {0.8151, -1.0101, 0.3210}, false, Eigen::Vector3d::Zero()},
  };
  std::vector<Eigen::Isometry3d> poses;
  model().computeLinkPoses(full(&kZero, &kZero), poses);
  GroupKinematics kin(model(), right());
  kin.setConfiguration(kNeutral.data());  // move away first, then back to zero
  kin.setConfiguration(kZero.data());
  for (const Row& r : rows) {
    const int li = link(r.frame);
    ASSERT_GE(li, 0);
    const std::array<const Eigen::Isometry3d*, 2> both = {&poses[static_cast<std::size_t>(li)], &kin.rootTLink(li)};
    for (const Eigen::Isometry3d* pose : both) {
      expectNear(pose->translation(), r.position, kTol, std::string(r.frame) + " origin");
      if (r.has_axis) {
        // The z axis of each joint frame is its joint axis (every arm axis is 0 0 1).
        expectNear(pose->linear().col(2), r.axis, kTol, std::string(r.frame) + " joint axis");
        const Link& l = model().links()[static_cast<std::size_t>(li)];
        EXPECT_EQ(l.joint_type, JointType::Revolute) << r.frame;
        expectNear(l.axis, Eigen::Vector3d::UnitZ(), 1e-15, std::string(r.frame) + " local axis");
      }
    }
  }
  // FACTS §6: the head frame at head_pan = 0.
  expectNear(poses[static_cast<std::size_t>(link("head"))].translation(), {0.06, 0.0, 0.686}, kTol, "head");
  // FACTS §0: torso coincides with base.
  EXPECT_TRUE(poses[static_cast<std::size_t>(link("torso"))].isApprox(Eigen::Isometry3d::Identity(), 1e-15));
}

// Random configuration of a group within its limits.
Eigen::VectorXd randomWithinLimits(const JointGroup& g, std::mt19937_64& rng) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(g.dof()));
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    std::uniform_real_distribution<double> u(g.lowerLimits()[i], g.upperLimits()[i]);
    q[i] = u(rng);
  }
  return q;
}

double poseError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::max((a.translation() - b.translation()).cwiseAbs().maxCoeff(),
                  (a.linear() - b.linear()).cwiseAbs().maxCoeff());
}

TEST_F(BaxterFk, GroupKinematicsEqualsComputeLinkPoses) {
  // A non-trivial reference for the joints outside the group: left arm at its untuck
  // values, head turned.
  const Arm left_untuck = {-0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.50};
  Eigen::VectorXd reference = full(nullptr, &left_untuck);
  reference[model().jointIndex("head_pan")] = 0.3;

  std::vector<Eigen::Isometry3d> reference_poses;
  model().computeLinkPoses(reference, reference_poses);

  GroupKinematics kin(model(), right(), reference);
  ASSERT_EQ(kin.rootTLinks().size(), model().links().size());

  std::mt19937_64 rng(20240531);
  std::vector<Eigen::Isometry3d> poses;
  std::size_t left_links = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = randomWithinLimits(right(), rng);
    kin.setConfiguration(q);
    Eigen::VectorXd all = reference;
    for (std::size_t i = 0; i < right().dof(); ++i) {
      all[right().modelJointIndices()[i]] = q[static_cast<Eigen::Index>(i)];
    }
    model().computeLinkPoses(all, poses);
    left_links = 0;
    for (std::size_t li = 0; li < poses.size(); ++li) {
      const std::string& name = model().links()[li].name;
      ASSERT_LT(poseError(kin.rootTLinks()[li], poses[li]), 1e-12) << "trial " << trial << " link " << name;
      if (!right().moves(static_cast<int>(li))) {
        // Links that do not move with the right arm (left arm, head, torso) keep their
        // reference pose.
        ASSERT_LT(poseError(kin.rootTLinks()[li], reference_poses[li]), 1e-12) << "trial " << trial << " " << name;
      }
      if (name.rfind("left_", 0) == 0) {
        ++left_links;
        EXPECT_FALSE(right().moves(static_cast<int>(li))) << name;
        ASSERT_LT(poseError(kin.rootTLinks()[li], reference_poses[li]), 1e-12) << "trial " << trial << " " << name;
      }
    }
  }
  EXPECT_GE(left_links, 12u);  // the left arm exists and was checked
  // The right arm's own links do move with the group.
  for (const char* n : {"right_upper_shoulder", "right_wrist", "right_hand", "right_gripper"}) {
    EXPECT_TRUE(right().moves(link(n))) << n;
  }
  EXPECT_FALSE(right().moves(link("right_arm_mount")));
  EXPECT_FALSE(right().moves(link("torso")));
}


// The complete model (baxter.urdf) is the primitive model's kinematics plus the gripper: every
// link both have is in the same place at any configuration, the gripper base is 0.025 m and the
// tool frame (right_gripper, between the fingertips) 0.1577 m past the hand along its z axis, and
// the fingers sit fully open at +-0.040166 m along the gripper base's y axis (README: "tool frame").
TEST(CompleteModel, IsThePrimitiveKinematicsWithTheToolFrameBetweenTheFingertips) {
  const RobotModel primitive = RobotModel::fromUrdfFile(kUrdf);
  const RobotModel complete = RobotModel::fromUrdfFile(SAFEPLAN_SOURCE_DIR "/scenarios/robots/baxter/baxter.urdf");
  ASSERT_EQ(complete.joints().size(), primitive.joints().size());
  std::mt19937_64 rng(12);
  std::vector<Eigen::Isometry3d> p_poses, c_poses;
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd qp(static_cast<Eigen::Index>(primitive.joints().size()));
    Eigen::VectorXd qc(qp.size());
    for (std::size_t j = 0; j < primitive.joints().size(); ++j) {
      const Joint& joint = primitive.joints()[j];
      qp[static_cast<Eigen::Index>(j)] = std::uniform_real_distribution<double>(joint.limits.lower, joint.limits.upper)(rng);
      const int cj = complete.jointIndex(joint.name);
      ASSERT_GE(cj, 0) << joint.name;
      qc[cj] = qp[static_cast<Eigen::Index>(j)];
    }
    primitive.computeLinkPoses(qp, p_poses);
    complete.computeLinkPoses(qc, c_poses);
    auto pose = [&](const char* name) { return c_poses[static_cast<std::size_t>(complete.linkIndex(name))]; };
    for (std::size_t li = 0; li < primitive.links().size(); ++li) {
      const std::string& name = primitive.links()[li].name;
      const int ci = complete.linkIndex(name);
      if (name.find("gripper") != std::string::npos || name.rfind("collision_head", 0) == 0) continue;
      ASSERT_GE(ci, 0) << name;
      ASSERT_LT(poseError(c_poses[static_cast<std::size_t>(ci)], p_poses[li]), 1e-12) << name;
    }
    for (const std::string side : {"right", "left"}) {
      const Eigen::Isometry3d hand = pose((side + "_hand").c_str());
      const Eigen::Isometry3d tool = hand * Eigen::Translation3d(0, 0, 0.1577);
      ASSERT_LT(poseError(pose((side + "_gripper").c_str()), tool), 1e-12) << side;
      ASSERT_LT(poseError(pose((side + "_gripper_base").c_str()), hand * Eigen::Translation3d(0, 0, 0.025)), 1e-12);
      const std::string p = side.substr(0, 1);
      const Eigen::Isometry3d base = pose((side + "_gripper_base").c_str());
      ASSERT_LT(poseError(pose((p + "_gripper_l_finger").c_str()), base * Eigen::Translation3d(0, 0.040166, 0.02)), 1e-12);
      ASSERT_LT(poseError(pose((p + "_gripper_r_finger").c_str()), base * Eigen::Translation3d(0, -0.040166, 0.02)), 1e-12);
    }
  }
  // FACTS §6 at zero: the primitive's right_gripper (0.025 past the hand) at (0.8151, -1.0101,
  // 0.3210), the hand's z axis (0.7071, -0.7071, 0): the complete tool frame lies 0.1327 m
  // further along it.
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(complete.joints().size()));
  complete.computeLinkPoses(zero, c_poses);
  const Eigen::Vector3d tool = c_poses[static_cast<std::size_t>(complete.linkIndex("right_gripper"))].translation();
  EXPECT_LT((tool - (Eigen::Vector3d(0.815139, -1.010142, 0.320976) + 0.1327 * Eigen::Vector3d(M_SQRT1_2, -M_SQRT1_2, 0))).norm(), 1e-5);
}

}  // namespace
}  // namespace safeplan
