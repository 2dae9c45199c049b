// The sphere model's guarantee for the complete Baxter's meshes (issue 12): the torso and
// pedestal pieces (scenarios/robots/baxter/meshes/, convex hulls) and the grippers' boxes.
// For every (link, obstacle) pair over 10,000 uniform configurations, exact - tolerance <=
// spheres <= exact (both <= 0 in contact): (a) the right arm with its gripper, covered by
// spheres, against the seven pieces placed as obstacles where the robot has them; (b) the
// pieces themselves on a moving link, covered by spheres, against random boxes.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "safeplan/collision/distance_engine.hpp"
#include "input_support.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

constexpr double kTolerance = 0.01;
const char* const kPieces[] = {"torso_piece_1", "torso_piece_2", "torso_piece_3", "torso_piece_6",
                               "torso_piece_7", "pedestal_piece_1", "pedestal_piece_2"};

struct Worst {
  std::size_t pairs = 0, contacts = 0, near = 0;
  double gap = 0.0;      // exact - spheres, at most the tolerance
  double excess = -1.0;  // spheres - exact, at most 0
};

// Checks every pair of one configuration, with a little slack for GJK on convex pieces.
void check(const DistanceEngine& engine, const Eigen::VectorXd& q, DistanceWorkspace& ws, Worst& w) {
  DistanceReport spheres, exact;
  engine.obstacleDistances(q.data(), DistanceModel::Spheres, ws, spheres);
  engine.obstacleDistances(q.data(), DistanceModel::Exact, ws, exact);
  for (std::size_t i = 0; i < spheres.pair_distance.size(); ++i) {
    const double s = spheres.pair_distance[i], e = exact.pair_distance[i];
    ++w.pairs;
    if (e <= 0.0) {
      ++w.contacts;
      ASSERT_LE(s, 1e-6) << "spheres miss a contact, pair " << i;
      continue;
    }
    w.near += e < 0.05 ? 1 : 0;
    w.gap = std::max(w.gap, e - s);
    w.excess = std::max(w.excess, s - e);
    ASSERT_LE(s, e + 1e-6) << "spheres farther than the exact distance, pair " << i;
    ASSERT_GE(s, e - kTolerance - 1e-9) << "spheres more than the tolerance nearer, pair " << i;
  }
}

TEST(BaxterPieces, TheArmAndGripperSpheresKeepTheGuaranteeAgainstTheTorsoAndPedestalPieces) {
  const test::BaxterRightArm b;
  const Link& torso = b.model.links()[static_cast<std::size_t>(b.model.linkIndex("torso"))];
  const Link& pedestal = b.model.links()[static_cast<std::size_t>(b.model.linkIndex("pedestal"))];
  std::vector<Obstacle> pieces;
  for (const Link* link : {&torso, &pedestal}) {
    for (const CollisionPrimitive& p : link->collisions) {
      ASSERT_EQ(p.shape.type, ShapeType::Convex) << p.name;
      Obstacle o;
      o.name = p.name;
      o.shape = p.shape;
      o.root_T_obstacle = p.link_T_shape;  // torso and pedestal are at the root frame
      pieces.push_back(o);
    }
  }
  ASSERT_EQ(pieces.size(), 7u);
  DistanceEngineOptions options;
  options.sphere_tolerance = kTolerance;
  const DistanceEngine engine(b.model, b.group, pieces, {}, options);
  const auto ws = engine.makeWorkspace();
  std::mt19937_64 rng(1213);
  Worst w;
  const int configurations = test::sanitizerScaled(10000);
  for (int c = 0; c < configurations; ++c) {
    check(engine, test::randomConfiguration(b.group, rng), *ws, w);
    if (HasFatalFailure()) return;
  }
  std::printf("arm vs pieces: %zu pairs, %zu in contact, %zu within 5 cm; max exact - spheres %.4f m, max spheres - exact %.2e m\n",
              w.pairs, w.contacts, w.near, w.gap, w.excess);
  EXPECT_GT(w.contacts, 0u);  // the arm reaches the body in some configurations
  EXPECT_GT(w.near, static_cast<std::size_t>(configurations / 10));
}

TEST(BaxterPieces, ThePiecesAsMovingLinksKeepTheGuarantee) {
  // A two-joint arm carrying all seven pieces (shifted onto its forearm), among random boxes.
  test::TempDir dir;
  std::string urdf = R"(<robot name="carrier"><link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="upper"/>
  <joint name="j2" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0.3 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <link name="fore">)";
  for (const char* piece : kPieces) {
    urdf += std::string("<collision><origin xyz=\"0.4 0 0\"/><geometry><mesh filename=\"") +
            test::sourcePath(std::string("scenarios/robots/baxter/meshes/") + piece + ".stl") + "\"/></geometry></collision>";
  }
  urdf += "</link></robot>";
  const RobotModel model = RobotModel::fromUrdfString(urdf, (dir.path() / "carrier.urdf").string());
  const JointGroup group(model, "base", {"fore"});
  std::mt19937_64 rng(1214);
  Worst w;
  for (int scene = 0; scene < 10; ++scene) {
    std::vector<Obstacle> boxes;
    std::uniform_real_distribution<double> size(0.03, 0.3);
    for (int i = 0; i < 6; ++i) {
      Obstacle o;
      o.name = "box" + std::to_string(i);
      o.shape = Shape::box(Eigen::Vector3d(size(rng), size(rng), size(rng)));
      o.root_T_obstacle = test::randomPose(rng, Eigen::Vector3d(-1.2, -1.2, -1.0), Eigen::Vector3d(1.2, 1.2, 1.4));
      boxes.push_back(o);
    }
    DistanceEngineOptions options;
    options.sphere_tolerance = kTolerance;
    const DistanceEngine engine(model, group, boxes, {}, options);
    if (scene == 0) std::printf("pieces as a link: %zu spheres\n", engine.sphereCount());
    const auto ws = engine.makeWorkspace();
    for (int c = 0; c < 1000; ++c) {
      check(engine, test::randomConfiguration(group, rng), *ws, w);
      if (HasFatalFailure()) return;
    }
  }
  std::printf("pieces vs boxes: %zu pairs, %zu in contact, %zu within 5 cm; max exact - spheres %.4f m, max spheres - exact %.2e m\n",
              w.pairs, w.contacts, w.near, w.gap, w.excess);
  EXPECT_GT(w.contacts, 0u);
  EXPECT_GT(w.near, 100u);
}

}  // namespace
}  // namespace safeplan
