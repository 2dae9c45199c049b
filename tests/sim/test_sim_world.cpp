// The Bullet world of the simulation: the multibody built from the robot model has the
// model's kinematics, and its closest-point distances agree with the distance engine.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/physics_world.hpp"
#include "test_support.hpp"

namespace safeplan::sim {
namespace {

const Scenario& balloons() {
  static const Scenario s = loadScenario(test::sourcePath("scenarios/balloons.yaml"));
  return s;
}

TEST(SimWorld, MultibodyLinkPosesMatchTheKinematicModel) {
  const Scenario& sc = balloons();
  PhysicsWorld world(sc);
  GroupKinematics fk(*sc.scene.robot, *sc.scene.group, sc.reference);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*sc.scene.group, rng);
    world.resetRobot(q);
    fk.setConfiguration(q);
    EXPECT_LT((world.groupPositions() - q).lpNorm<Eigen::Infinity>(), 1e-6);
    const auto& poses = world.linkPoses();
    ASSERT_EQ(poses.size(), sc.scene.robot->links().size());
    for (std::size_t l = 0; l < poses.size(); ++l) {
      const Eigen::Isometry3d& expected = fk.rootTLink(static_cast<int>(l));
      // Bullet is built in single precision: about 1e-6 m over the arm's reach.
      EXPECT_LT((poses[l].translation() - expected.translation()).norm(), 2e-5) << sc.scene.robot->links()[l].name;
      EXPECT_LT((poses[l].linear() - expected.linear()).norm(), 2e-5) << sc.scene.robot->links()[l].name;
    }
  }
}

// Bullet's own closest points (GJK) check the world's collision shapes (the ones contacts
// happen with) against the distance engine (FCL): the same shapes at the same poses, by an
// independent algorithm. Bullet's GJK stops once a new support point lies within 1 cm of an
// earlier one (GJK_DUPLICATED_EPS), which leaves up to a few millimetres (worst seen: 7.6 mm,
// a Baxter cylinder against a 5 mm rod); so the simulation measures with the distance engine
// (measurement.hpp, held to 1e-3 m in test_sim), and this test holds Bullet to 1 cm, enough to
// catch a wrong size, frame or margin of any shape.
TEST(SimWorld, BulletClosestPointsAgreeWithTheDistanceEngine) {
  const Scenario& sc = balloons();
  PhysicsWorld world(sc);
  DistanceEngineOptions options;
  options.reference = sc.reference;
  const DistanceEngine engine(*sc.scene.robot, *sc.scene.group, sc.allObstacles(), sc.scene.self_collision_exemptions,
                              options);
  const auto ws = engine.makeWorkspace();
  DistanceReport report;
  std::mt19937_64 rng(12);
  int near_pairs = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*sc.scene.group, rng);
    world.resetRobot(q);
    engine.obstacleDistances(q.data(), DistanceModel::Exact, *ws, report);
    for (std::size_t s = 0; s < engine.linkSlots().size(); ++s) {
      for (std::size_t o = 0; o < engine.obstacles().size(); ++o) {
        const double expected = report.distance(s, o);
        if (expected < 0.0) continue;  // overlaps: depths by different algorithms
        near_pairs += expected < 0.1;
        EXPECT_NEAR(world.closestDistance(engine.linkSlots()[s], o), expected, 1e-2)
            << sc.scene.robot->links()[static_cast<std::size_t>(engine.linkSlots()[s])].name << " / "
            << engine.obstacles()[o].name;
      }
    }
  }
  EXPECT_GT(near_pairs, 30);  // the comparison covered pairs close to contact
}

}  // namespace
}  // namespace safeplan::sim
