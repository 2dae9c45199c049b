// The fast (sphere) distance model against the exact (FCL) model: conservative and within
// the covering tolerance, on random scenes and configurations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/model/self_collision.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

struct Baxter : test::BaxterRightArm {
  const JointGroup& right_arm = group;
};

TEST(DistanceEngine, SphereModelIsConservativeAndWithinToleranceOnRandomScenes) {
  const Baxter b;
  std::mt19937_64 rng(20261213);
  const double tolerance = 0.01;
  constexpr int kScenes = 20;
  constexpr int kConfigurationsPerScene = 500;  // 10,000 configurations in all
  std::size_t pairs = 0, colliding = 0, near = 0;
  double worst_excess = -1.0, worst_gap = 0.0;
  for (int scene = 0; scene < kScenes; ++scene) {
    DistanceEngineOptions options;
    options.sphere_tolerance = tolerance;
    const DistanceEngine engine(b.model, b.right_arm, test::randomObstacles(rng, 8), b.exemptions, options);
    const auto ws = engine.makeWorkspace();
    DistanceReport fast, exact;
    for (int c = 0; c < kConfigurationsPerScene; ++c) {
      const Eigen::VectorXd q = test::randomConfiguration(b.right_arm, rng);
      engine.obstacleDistances(q.data(), DistanceModel::Spheres, *ws, fast);
      engine.obstacleDistances(q.data(), DistanceModel::Exact, *ws, exact);
      ASSERT_EQ(fast.pair_distance.size(), exact.pair_distance.size());
      for (std::size_t i = 0; i < fast.pair_distance.size(); ++i) {
        const double f = fast.pair_distance[i], e = exact.pair_distance[i];
        ++pairs;
        if (e <= 0.0) {
          ++colliding;
          // The spheres enclose the link: a contact in the exact model is one in the fast model.
          ASSERT_LE(f, 0.0) << "scene " << scene << " configuration " << c << " pair " << i;
          continue;
        }
        if (e < 0.05) ++near;
        worst_excess = std::max(worst_excess, f - e);
        worst_gap = std::max(worst_gap, e - f);
        ASSERT_LE(f, e + 1e-9) << "fast distance exceeds exact: scene " << scene << " configuration " << c;
        ASSERT_LE(e - f, tolerance + 1e-9) << "fast distance too small: scene " << scene << " configuration " << c;
      }
      EXPECT_EQ(fast.in_collision, fast.min_distance <= 0.0);
    }
  }
  // The random scenes must exercise contacts and near misses, or the test proves little.
  EXPECT_GT(colliding, pairs / 200);
  EXPECT_GT(near, pairs / 200);
  RecordProperty("pairs", static_cast<int>(pairs));
  std::printf("pairs %zu, colliding %zu, within 5 cm %zu, max(fast-exact) %.3g, max(exact-fast) %.4f\n", pairs, colliding,
              near, worst_excess, worst_gap);
}

// obstacleDistances() computes most Spheres pairs in single precision (sphere_lanes.hpp) and
// subtracts an error bound; pairDistance() stays in double precision. Both loops (AVX-512
// where the processor has it, and the portable one) must keep every documented relation,
// for every shape and for 1 to 37 obstacles (full, partial and packed lane blocks), with
// an obstacle too far for single precision in some scenes.
TEST(DistanceEngine, SinglePrecisionLoopStaysWithinItsMarginOfTheDoubleOne) {
  const Baxter b;
  std::mt19937_64 rng(77);
  std::size_t pairs = 0, rechecked = 0;
  double worst_error_over_margin = 0.0;
  std::string loops;
  for (int count = 1; count <= 37; ++count) {
    std::vector<Obstacle> obstacles = test::randomObstacles(rng, count);
    if (count % 5 == 0) {  // beyond the reach of the single-precision bound: the double loop
      Obstacle far;
      far.name = "far";
      far.shape = Shape::box(Eigen::Vector3d(1.0, 1.0, 1.0));
      far.root_T_obstacle.translation() = Eigen::Vector3d(400.0, 0.0, 0.0);
      obstacles.push_back(far);
    }
    for (const bool avx512 : {true, false}) {
      DistanceEngineOptions options;
      options.allow_avx512 = avx512;
      const DistanceEngine engine(b.model, b.right_arm, obstacles, b.exemptions, options);
      if (count == 1) loops += std::string(" ") + engine.sphereLoopName();
      const double margin = engine.singlePrecisionMargin();
      ASSERT_GT(margin, 0.0);
      ASSERT_LT(margin, 1e-4);
      const auto ws = engine.makeWorkspace();
      DistanceReport report;
      for (int c = 0; c < 60; ++c) {
        const Eigen::VectorXd q = test::randomConfiguration(b.right_arm, rng);
        engine.obstacleDistances(q.data(), DistanceModel::Spheres, *ws, report);
        bool any_contact = false;
        for (std::size_t s = 0; s < engine.linkSlots().size(); ++s) {
          for (std::size_t o = 0; o < obstacles.size(); ++o) {
            const double f = report.distance(s, o);
            const double d = engine.pairDistance(q.data(), s, o, DistanceModel::Spheres, *ws);
            ++pairs;
            any_contact = any_contact || d <= 0.0;
            ASSERT_LE(f, d + 1e-12) << "count " << count << " configuration " << c;
            ASSERT_LE(d - f, 2.0 * margin) << "count " << count << " configuration " << c;
            if (d <= 0.0) {
              ASSERT_EQ(f, d) << "a contact is measured in double precision: count " << count;
            }
            if (f == d) {  // redone in double precision, which only near pairs are
              if (obstacles[o].name != "far") {
                ASSERT_LE(d, 3.0 * margin) << "count " << count;
              }
              ++rechecked;
            } else {
              worst_error_over_margin = std::max(worst_error_over_margin, std::abs(d - (f + margin)) / margin);
            }
          }
        }
        EXPECT_EQ(report.in_collision, any_contact);
      }
    }
  }
  EXPECT_GT(rechecked, pairs / 500);  // contacts were exercised
  EXPECT_LE(worst_error_over_margin, 1.0);
  std::printf("loops:%s; pairs %zu, redone in double %zu, largest rounding error %.3f of the margin\n", loops.c_str(),
              pairs, rechecked, worst_error_over_margin);
}

// setObstaclePoses(): an engine built at poses A and moved to poses B answers exactly as an
// engine built at B, with both models, for every shape, with a workspace made (and used)
// before the move; one obstacle moves from beyond the single-precision bound into reach
// and another the other way, so that the lanes' assignment changes too.
TEST(DistanceEngine, MovedObstaclesMeasureExactlyAsAnEngineBuiltThere) {
  const Baxter b;
  std::mt19937_64 rng(3101);
  const Eigen::Vector3d lo(-0.2, -1.3, -0.5), hi(1.3, 0.3, 1.0);
  std::size_t pairs = 0, contacts = 0;
  for (int scene = 0; scene < 4; ++scene) {
    std::vector<Obstacle> at_a = test::randomObstacles(rng, 13);
    at_a[0].shape = Shape::box(Eigen::Vector3d(0.2, 0.1, 0.3));  // every shape at least once
    at_a[1].shape = Shape::sphere(0.08);
    at_a[2].shape = Shape::cylinder(0.06, 0.4);
    at_a[3].shape = Shape::capsule(0.05, 0.3);
    std::vector<Eigen::Isometry3d> poses_b;
    for (std::size_t o = 0; o < at_a.size(); ++o) poses_b.push_back(test::randomPose(rng, lo, hi));
    at_a[4].root_T_obstacle.translation() = Eigen::Vector3d(400.0, 0.0, 0.0);  // far at A only
    poses_b[5].translation() = Eigen::Vector3d(0.0, -400.0, 0.0);               // far at B only
    std::vector<Obstacle> at_b = at_a;
    for (std::size_t o = 0; o < at_b.size(); ++o) at_b[o].root_T_obstacle = poses_b[o];

    DistanceEngine moved(b.model, b.right_arm, at_a, b.exemptions);
    const auto ws_moved = moved.makeWorkspace();
    DistanceReport rm, rf;
    const Eigen::VectorXd q0 = test::randomConfiguration(b.right_arm, rng);
    moved.evaluate(q0.data(), DistanceModel::Spheres, *ws_moved, rm);  // the workspace holds poses A's state
    moved.evaluate(q0.data(), DistanceModel::Exact, *ws_moved, rm);
    moved.setObstaclePoses(poses_b);
    const DistanceEngine fresh(b.model, b.right_arm, at_b, b.exemptions);
    const auto ws_fresh = fresh.makeWorkspace();

    ASSERT_EQ(moved.obstacles().size(), at_b.size());
    for (std::size_t o = 0; o < at_b.size(); ++o) {
      EXPECT_EQ(moved.obstacles()[o].name, at_b[o].name);
      EXPECT_TRUE(moved.obstacles()[o].root_T_obstacle.matrix() == poses_b[o].matrix());
    }
    EXPECT_STREQ(moved.sphereLoopName(), fresh.sphereLoopName());
    EXPECT_EQ(moved.singlePrecisionMargin(), fresh.singlePrecisionMargin());
    std::vector<double> bounds_moved, bounds_fresh;
    for (int c = 0; c < 25; ++c) {
      const Eigen::VectorXd q = c == 0 ? q0 : test::randomConfiguration(b.right_arm, rng);
      for (const auto model : {DistanceModel::Spheres, DistanceModel::Exact}) {
        moved.obstacleDistances(q.data(), model, *ws_moved, rm);
        fresh.obstacleDistances(q.data(), model, *ws_fresh, rf);
        ASSERT_EQ(rm.pair_distance.size(), rf.pair_distance.size());
        for (std::size_t i = 0; i < rf.pair_distance.size(); ++i) {
          ASSERT_EQ(rm.pair_distance[i], rf.pair_distance[i])
              << distanceModelName(model) << " scene " << scene << " configuration " << c << " pair " << i;
          ++pairs;
          contacts += rf.pair_distance[i] <= 0.0 ? 1 : 0;
        }
        EXPECT_EQ(rm.min_distance, rf.min_distance);
        EXPECT_EQ(rm.closest_link_slot, rf.closest_link_slot);
        EXPECT_EQ(rm.closest_obstacle, rf.closest_obstacle);
        EXPECT_EQ(rm.in_collision, rf.in_collision);
        for (std::size_t s = 0; s < fresh.linkSlots().size(); ++s) {
          for (std::size_t o = 0; o < at_b.size(); ++o) {
            ASSERT_EQ(moved.pairDistance(q.data(), s, o, model, *ws_moved), fresh.pairDistance(q.data(), s, o, model, *ws_fresh))
                << distanceModelName(model) << " scene " << scene << " configuration " << c;
          }
        }
      }
      moved.obstacleDistanceBounds(q.data(), *ws_moved, bounds_moved);
      fresh.obstacleDistanceBounds(q.data(), *ws_fresh, bounds_fresh);
      ASSERT_EQ(bounds_moved, bounds_fresh);
    }
    // One pose per obstacle, or nothing changes.
    EXPECT_THROW(moved.setObstaclePoses({}), std::invalid_argument);
    EXPECT_THROW(moved.setObstaclePoses(std::vector<Eigen::Isometry3d>(at_b.size() + 1)), std::invalid_argument);
    EXPECT_TRUE(moved.obstacles()[0].root_T_obstacle.matrix() == poses_b[0].matrix());
  }
  EXPECT_GT(contacts, 0u);  // contacts, whose values come from the double-precision recheck, were compared
  std::printf("compared %zu pairs (%zu in contact)\n", pairs, contacts);
}

TEST(DistanceEngine, ReportsTheClosestPairAndPerPairDistances) {
  const Baxter b;
  // One sphere obstacle 0.2 m in front of the neutral-pose gripper.
  Obstacle ball;
  ball.name = "ball";
  ball.shape = Shape::sphere(0.05);
  ball.root_T_obstacle.translation() = Eigen::Vector3d(0.6359 + 0.25, -0.8309, 0.1945);
  Obstacle far_box;
  far_box.name = "far";
  far_box.shape = Shape::box(Eigen::Vector3d(0.1, 0.1, 0.1));
  far_box.root_T_obstacle.translation() = Eigen::Vector3d(1.5, 1.5, 1.5);
  const DistanceEngine engine(b.model, b.right_arm, {ball, far_box}, b.exemptions);
  const auto ws = engine.makeWorkspace();
  Eigen::VectorXd neutral(7);
  neutral << 0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0;
  for (const auto model : {DistanceModel::Spheres, DistanceModel::Exact}) {
    DistanceReport r;
    engine.evaluate(neutral.data(), model, *ws, r);
    ASSERT_GE(r.closest_obstacle, 0);
    EXPECT_EQ(engine.obstacles()[static_cast<std::size_t>(r.closest_obstacle)].name, "ball");
    EXPECT_FALSE(r.in_collision);
    EXPECT_FALSE(r.self_collision);
    EXPECT_GT(r.min_distance, 0.05);
    EXPECT_LT(r.min_distance, 0.25);
    EXPECT_EQ(r.pair_distance.size(), engine.linkSlots().size() * 2);
    for (std::size_t s = 0; s < engine.linkSlots().size(); ++s) {
      EXPECT_GE(r.distance(s, 0), r.min_distance);
      EXPECT_GT(r.distance(s, 1), 1.0);  // the far box is more than a metre from every link
    }
  }
}

TEST(DistanceEngine, NoObstacleMeansInfiniteClearance) {
  const Baxter b;
  const DistanceEngine engine(b.model, b.right_arm, {}, b.exemptions);
  const auto ws = engine.makeWorkspace();
  DistanceReport r;
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  engine.evaluate(q.data(), DistanceModel::Spheres, *ws, r);
  EXPECT_TRUE(std::isinf(r.min_distance));
  EXPECT_FALSE(r.closest_link_slot.valid());
  EXPECT_FALSE(r.in_collision);
}

TEST(DistanceEngine, RejectsANonPositiveTolerance) {
  const Baxter b;
  DistanceEngineOptions options;
  options.sphere_tolerance = 0.0;
  EXPECT_THROW(DistanceEngine(b.model, b.right_arm, {}, b.exemptions, options), std::invalid_argument);
}

}  // namespace
}  // namespace safeplan
