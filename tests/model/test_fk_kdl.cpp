// Independent cross-check of GroupKinematics with orocos-KDL. The KDL tree is built here
// directly from urdfdom's parse of the same file (kdl_parser is not used: it is not part
// of the project's dependencies), so the only shared code is the URDF parser.
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>
#include <kdl/tree.hpp>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/model/robot_model.hpp"

namespace safeplan {
namespace {

constexpr double kTol = 1e-9;
constexpr int kSamples = 1000;
// FACTS.md describes Rethink's URDF, whose kinematics and primitives baxter_primitive.urdf keeps
// (baxter.urdf adds the gripper: its tool frame lies further out, see CompleteModel below).
const std::string kUrdf = SAFEPLAN_SOURCE_DIR "/scenarios/robots/baxter/baxter_primitive.urdf";

KDL::Vector toKdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

KDL::Frame toKdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    toKdl(p.position));
}

// The joint between a link and its parent, expressed in the parent frame (KDL's
// convention: axis and origin of the joint in the frame the segment hangs from).
KDL::Joint toKdl(const urdf::Joint& j) {
  const KDL::Frame parent_T_joint = toKdl(j.parent_to_joint_origin_transform);
  switch (j.type) {
    case urdf::Joint::FIXED:
      return KDL::Joint(j.name, KDL::Joint::None);
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(j.name, parent_T_joint.p, parent_T_joint.M * toKdl(j.axis), KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(j.name, parent_T_joint.p, parent_T_joint.M * toKdl(j.axis), KDL::Joint::TransAxis);
    default:
      throw std::runtime_error("joint '" + j.name + "': type not supported by this test");
  }
}

void addChildren(KDL::Tree& tree, const urdf::LinkConstSharedPtr& link) {
  for (const auto& child : link->child_links) {
    const urdf::Joint& joint = *child->parent_joint;
    const KDL::Segment segment(child->name, toKdl(joint), toKdl(joint.parent_to_joint_origin_transform));
    if (!tree.addSegment(segment, link->name)) {
      throw std::runtime_error("KDL::Tree::addSegment failed for '" + child->name + "'");
    }
    addChildren(tree, child);
  }
}

KDL::Tree buildTree(const urdf::ModelInterface& model) {
  const auto root = model.getRoot();
  KDL::Tree tree(root->name);
  addChildren(tree, root);
  return tree;
}

Eigen::Isometry3d toEigen(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    t.translation()[r] = f.p(r);
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
  }
  return t;
}

class KdlCrossCheck : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    urdf_ = urdf::parseURDFFile(kUrdf);
    ASSERT_TRUE(urdf_) << "urdfdom could not parse " << kUrdf;
    tree_ = new KDL::Tree(buildTree(*urdf_));
    model_ = new RobotModel(RobotModel::fromUrdfFile(kUrdf));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete tree_;
    model_ = nullptr;
    tree_ = nullptr;
    urdf_.reset();
  }

  static KDL::Chain chain(const std::string& tip) {
    KDL::Chain c;
    EXPECT_TRUE(tree_->getChain("base", tip, c)) << "no KDL chain base -> " << tip;
    return c;
  }

  // Runs `samples` random group configurations within limits; for every chain, compares
  // each segment's frame with the pose of the same link from GroupKinematics.
  static void crossCheck(const JointGroup& group, const std::vector<std::string>& tips, std::uint64_t seed) {
    std::vector<KDL::Chain> chains;
    for (const auto& tip : tips) chains.push_back(chain(tip));

    // For every chain: group index of each movable KDL joint, in chain order, and the
    // model link of each segment.
    std::vector<std::vector<int>> joint_map(chains.size());
    std::vector<std::vector<int>> segment_link(chains.size());
    for (std::size_t c = 0; c < chains.size(); ++c) {
      for (unsigned s = 0; s < chains[c].getNrOfSegments(); ++s) {
        const KDL::Segment& seg = chains[c].getSegment(s);
        const int li = model_->linkIndex(seg.getName());
        ASSERT_GE(li, 0) << "KDL segment " << seg.getName() << " is not a model link";
        segment_link[c].push_back(li);
        if (seg.getJoint().getType() != KDL::Joint::None) {
          const int gi = group.indexOf(seg.getJoint().getName());
          ASSERT_GE(gi, 0) << "joint " << seg.getJoint().getName() << " is not in the group";
          joint_map[c].push_back(gi);
        }
      }
      ASSERT_EQ(joint_map[c].size(), chains[c].getNrOfJoints());
    }

    std::vector<KDL::ChainFkSolverPos_recursive> solvers;
    solvers.reserve(chains.size());
    for (const auto& c : chains) solvers.emplace_back(c);

    GroupKinematics kin(*model_, group);
    std::mt19937_64 rng(seed);
    std::vector<std::uniform_real_distribution<double>> dist;
    for (std::size_t i = 0; i < group.dof(); ++i) {
      const auto e = static_cast<Eigen::Index>(i);
      dist.emplace_back(group.lowerLimits()[e], group.upperLimits()[e]);
    }

    Eigen::VectorXd q(static_cast<Eigen::Index>(group.dof()));
    double worst_p = 0.0, worst_r = 0.0;
    std::size_t compared = 0;
    for (int sample = 0; sample < kSamples; ++sample) {
      for (std::size_t i = 0; i < group.dof(); ++i) q[static_cast<Eigen::Index>(i)] = dist[i](rng);
      kin.setConfiguration(q);
      for (std::size_t c = 0; c < chains.size(); ++c) {
        KDL::JntArray jq(chains[c].getNrOfJoints());
        for (std::size_t j = 0; j < joint_map[c].size(); ++j) jq(static_cast<unsigned>(j)) = q[joint_map[c][j]];
        std::vector<KDL::Frame> frames(chains[c].getNrOfSegments());
        ASSERT_GE(solvers[c].JntToCart(jq, frames), 0) << "KDL FK failed";
        for (std::size_t s = 0; s < frames.size(); ++s) {
          const Eigen::Isometry3d kdl = toEigen(frames[s]);
          const Eigen::Isometry3d& ours = kin.rootTLink(segment_link[c][s]);
          const double ep = (kdl.translation() - ours.translation()).cwiseAbs().maxCoeff();
          const double er = (kdl.linear() - ours.linear()).cwiseAbs().maxCoeff();
          worst_p = std::max(worst_p, ep);
          worst_r = std::max(worst_r, er);
          ++compared;
          ASSERT_LT(ep, kTol) << "sample " << sample << " segment " << chains[c].getSegment(static_cast<unsigned>(s)).getName()
                              << " position: KDL " << kdl.translation().transpose() << ", ours "
                              << ours.translation().transpose();
          ASSERT_LT(er, kTol) << "sample " << sample << " segment " << chains[c].getSegment(static_cast<unsigned>(s)).getName()
                              << " rotation: KDL\n" << kdl.linear() << "\nours\n" << ours.linear();
        }
      }
    }
    RecordProperty("worst_position_error", std::to_string(worst_p));
    RecordProperty("worst_rotation_error", std::to_string(worst_r));
    std::printf("  %zu frames compared, worst position error %.3g m, worst rotation-matrix error %.3g\n",
                compared, worst_p, worst_r);
  }

  static urdf::ModelInterfaceSharedPtr urdf_;
  static KDL::Tree* tree_;
  static RobotModel* model_;
};

urdf::ModelInterfaceSharedPtr KdlCrossCheck::urdf_;
KDL::Tree* KdlCrossCheck::tree_ = nullptr;
RobotModel* KdlCrossCheck::model_ = nullptr;

TEST_F(KdlCrossCheck, TreeAndChainsHaveTheExpectedShape) {
  EXPECT_EQ(tree_->getNrOfSegments() + 1, model_->links().size());  // KDL does not count the root
  EXPECT_EQ(tree_->getNrOfJoints(), model_->joints().size());
  for (const char* tip : {"right_gripper", "left_gripper"}) {
    const KDL::Chain c = chain(tip);
    // FACTS §6: 12 segments and 7 joints from base to the gripper.
    EXPECT_EQ(c.getNrOfSegments(), 12u) << tip;
    EXPECT_EQ(c.getNrOfJoints(), 7u) << tip;
  }
}

TEST_F(KdlCrossCheck, ZeroConfigurationMatchesFacts) {
  // Sanity check of the hand-built KDL tree itself against FACTS §6.
  const KDL::Chain c = chain("right_gripper");
  KDL::ChainFkSolverPos_recursive fk(c);
  KDL::JntArray q(c.getNrOfJoints());
  KDL::Frame f;
  ASSERT_GE(fk.JntToCart(q, f), 0);
  EXPECT_NEAR(f.p.x(), 0.815139, 1e-6);
  EXPECT_NEAR(f.p.y(), -1.010142, 1e-6);
  EXPECT_NEAR(f.p.z(), 0.320976, 1e-6);
}

TEST_F(KdlCrossCheck, RightArmGroupMatchesKdl) {
  const JointGroup group(*model_, "base", {"right_gripper"});
  ASSERT_EQ(group.dof(), 7u);
  crossCheck(group, {"right_gripper"}, 0x5afe91a4ULL);
}

TEST_F(KdlCrossCheck, BothArmsGroupMatchesKdl) {
  const JointGroup group(*model_, "base", {"right_gripper", "left_gripper"});
  ASSERT_EQ(group.dof(), 14u);
  EXPECT_EQ(group.jointNames().front(), "right_s0");
  EXPECT_EQ(group.jointNames()[7], "left_s0");
  crossCheck(group, {"right_gripper", "left_gripper"}, 0xba7e12ULL);
}

}  // namespace
}  // namespace safeplan
