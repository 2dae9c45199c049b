// The fast (sphere) distance model against the exact (FCL) model: conservative and within
// the covering tolerance, on random scenes and configurations.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/geometry/stl_file.hpp"
#include "safeplan/geometry/convex_polytope.hpp"
#include "safeplan/model/self_collision.hpp"
#include "fcl_support.hpp"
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

// The gripper's fingers are 6.5-13.5 mm thick: covered at the engine's 1 cm they would be
// three times as thick. Primitives thinner than twice the tolerance get thin_part_tolerance:
// their links' distances are within it of the exact ones, the other links' within the
// tolerance. Asserted on the links made of thin boxes only (the fingers), over 4,000
// random configurations among random obstacles in the arm's workspace.
TEST(DistanceEngine, ThinPartsAreCoveredWithinTheThinPartTolerance) {
  const Baxter b;
  std::mt19937_64 rng(20261215);
  DistanceEngineOptions options;
  options.sphere_tolerance = 0.01;
  options.thin_part_tolerance = 0.003;
  std::size_t near = 0;
  double worst_gap = 0.0;
  for (int scene = 0; scene < 8; ++scene) {
    const DistanceEngine engine(b.model, b.right_arm, test::randomObstacles(rng, 8), b.exemptions, options);
    const auto ws = engine.makeWorkspace();
    std::vector<std::size_t> finger_slots;
    for (std::size_t l = 0; l < engine.linkSlots().size(); ++l) {
      if (engine.linkName(LinkSlot{static_cast<int>(l)}).find("finger") != std::string::npos) finger_slots.push_back(l);
    }
    ASSERT_EQ(finger_slots.size(), 2u);
    DistanceReport fast, exact;
    for (int c = 0; c < 500; ++c) {
      const Eigen::VectorXd q = test::randomConfiguration(b.right_arm, rng);
      engine.obstacleDistances(q.data(), DistanceModel::Spheres, *ws, fast);
      engine.obstacleDistances(q.data(), DistanceModel::Exact, *ws, exact);
      for (const std::size_t l : finger_slots) {
        for (std::size_t o = 0; o < exact.obstacle_count; ++o) {
          const double f = fast.distance(l, o), e = exact.distance(l, o);
          if (e <= 0.0) {
            ASSERT_LE(f, 0.0);
            continue;
          }
          if (e < 0.05) ++near;
          worst_gap = std::max(worst_gap, e - f);
          ASSERT_LE(f, e + 1e-9);
          ASSERT_LE(e - f, options.thin_part_tolerance + 1e-9)
              << engine.linkName(LinkSlot{static_cast<int>(l)}) << ", scene " << scene << " configuration " << c;
        }
      }
    }
  }
  EXPECT_GT(near, 100u);  // the fingers must come near the obstacles, or this proves little
  std::printf("finger pairs within 5 cm %zu, max(exact-fast) %.4f m\n", near, worst_gap);
  // And the tolerance is what sets it: with thin parts at the engine's tolerance the fingers
  // have fewer spheres.
  DistanceEngineOptions coarse = options;
  coarse.thin_part_tolerance = coarse.sphere_tolerance;
  const DistanceEngine fine_engine(b.model, b.right_arm, {}, b.exemptions, options);
  const DistanceEngine coarse_engine(b.model, b.right_arm, {}, b.exemptions, coarse);
  EXPECT_GT(fine_engine.sphereCount(), coarse_engine.sphereCount());
}

// exact_below: a pair whose sphere distance is below it gets the exact model's value, in both
// obstacleDistances() and pairDistance(); every other pair keeps the spheres' value. So every
// contact verdict is the exact model's, and a configuration the spheres alone would call a
// contact, whose real links are clear, is free.
TEST(DistanceEngine, PairsBelowExactBelowAreMeasuredExactly) {
  const Baxter b;
  std::mt19937_64 rng(20261216);
  DistanceEngineOptions spheres_only, refined;
  refined.exact_below = 0.01;
  std::size_t refined_pairs = 0, opened = 0, contacts = 0;
  for (int scene = 0; scene < 6; ++scene) {
    const std::vector<Obstacle> obstacles = test::randomObstacles(rng, 8);
    const DistanceEngine plain(b.model, b.right_arm, obstacles, b.exemptions, spheres_only);
    const DistanceEngine engine(b.model, b.right_arm, obstacles, b.exemptions, refined);
    const auto ws = engine.makeWorkspace();
    DistanceReport sphere, mixed, exact;
    for (int c = 0; c < 400; ++c) {
      const Eigen::VectorXd q = test::randomConfiguration(b.right_arm, rng);
      plain.obstacleDistances(q.data(), DistanceModel::Spheres, *ws, sphere);
      engine.obstacleDistances(q.data(), DistanceModel::Spheres, *ws, mixed);
      engine.obstacleDistances(q.data(), DistanceModel::Exact, *ws, exact);
      for (std::size_t i = 0; i < exact.pair_distance.size(); ++i) {
        const std::size_t s = i / exact.obstacle_count, o = i % exact.obstacle_count;
        const double single = engine.pairDistance(q.data(), s, o, DistanceModel::Spheres, *ws);
        const double sphere_double = plain.pairDistance(q.data(), s, o, DistanceModel::Spheres, *ws);
        if (sphere_double < refined.exact_below) {
          ++refined_pairs;
          ASSERT_EQ(single, exact.pair_distance[i]) << "scene " << scene << " configuration " << c << " pair " << i;
          ASSERT_EQ(mixed.pair_distance[i], exact.pair_distance[i]);
        } else {
          ASSERT_EQ(single, sphere_double);
          // Refined here alone only when the single-precision value fell below exact_below.
          if (mixed.pair_distance[i] != sphere.pair_distance[i]) {
            ASSERT_LT(sphere.pair_distance[i], refined.exact_below);
            ASSERT_EQ(mixed.pair_distance[i], exact.pair_distance[i]);
          }
        }
        ASSERT_EQ(mixed.pair_distance[i] <= 0.0, exact.pair_distance[i] <= 0.0);
        ASSERT_EQ(single <= 0.0, exact.pair_distance[i] <= 0.0);
        if (exact.pair_distance[i] <= 0.0) ++contacts;
        if (sphere.pair_distance[i] <= 0.0 && exact.pair_distance[i] > 0.0) ++opened;
      }
      ASSERT_EQ(mixed.in_collision, exact.in_collision);
    }
  }
  // The scenes must bring pairs into contact and into the spheres' tolerance of it.
  EXPECT_GT(contacts, 100u);
  EXPECT_GT(opened, 20u);
  std::printf("pairs measured exactly %zu, contacts %zu, sphere contacts that are free %zu\n", refined_pairs, contacts,
              opened);
}

TEST(DistanceEngine, RejectsANegativeOrNonFiniteExactBelow) {
  const Baxter b;
  for (const double d : {-0.001, std::numeric_limits<double>::infinity(), std::nan("")}) {
    DistanceEngineOptions options;
    options.exact_below = d;
    EXPECT_THROW(DistanceEngine(b.model, b.right_arm, {}, b.exemptions, options), std::invalid_argument) << d;
  }
}

TEST(DistanceEngine, RejectsANonPositiveThinPartTolerance) {
  const Baxter b;
  DistanceEngineOptions options;
  options.thin_part_tolerance = 0.0;
  EXPECT_THROW(DistanceEngine(b.model, b.right_arm, {}, b.exemptions, options), std::invalid_argument);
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


// Issue 12: collision meshes (convex hulls) on a moving link and on a fixed link, and a convex
// obstacle among obstacles of every other shape. The sphere model keeps its guarantee
// (exact - tolerance <= spheres <= exact) against FCL on 10,000 random configurations, the
// fixed mesh's static kernels give lower bounds on the self pairs' distances, and the
// self-collision verdict is FCL's (checked here with the test's own FCL convex objects).
namespace meshes {

// An ASCII STL of the hull of `points`' triangles (the test's own writer).
void writeStl(const std::string& path, const std::vector<Eigen::Vector3d>& points) {
  const auto hull = ConvexPolytope::hullOf(points);
  std::ofstream out(path);
  out << "solid piece\n";
  for (const auto& t : hull->triangles()) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (const int i : t) {
      const Eigen::Vector3d& v = hull->vertices()[static_cast<std::size_t>(i)];
      out << "   vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid piece\n";
}

std::vector<Eigen::Vector3d> randomCloud(std::mt19937_64& rng, int n, const Eigen::Vector3d& half) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) out.emplace_back(u(rng) * half.x(), u(rng) * half.y(), u(rng) * half.z());
  return out;
}

// A three-joint arm on a base whose collision is a mesh; the upper arm's collision is a mesh
// too, off its link origin; the fore arm is a cylinder.
std::string writeRobot(const std::string& dir, std::mt19937_64& rng) {
  std::filesystem::create_directories(dir);
  std::vector<Eigen::Vector3d> base = randomCloud(rng, 40, Eigen::Vector3d(0.25, 0.2, 0.15));
  writeStl(dir + "/base.stl", base);
  std::vector<Eigen::Vector3d> upper = randomCloud(rng, 24, Eigen::Vector3d(0.05, 0.06, 0.2));
  for (auto& v : upper) v.z() += 0.2;
  writeStl(dir + "/upper.stl", upper);
  const std::string urdf = dir + "/meshes.urdf";
  std::ofstream out(urdf);
  out << R"(<robot name="meshes">
  <link name="base"><collision><origin xyz="0 0 0.15"/><geometry><mesh filename="base.stl"/></geometry></collision></link>
  <link name="shoulder"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="upper"><collision><geometry><mesh filename="upper.stl"/></geometry></collision></link>
  <link name="fore"><collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.04" length="0.3"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="shoulder"/><origin xyz="0 0 0.4"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="shoulder"/><child link="upper"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0 0 0.4"/>
    <axis xyz="0 1 0"/><limit lower="-2.8" upper="2.8" effort="1" velocity="1"/></joint>
</robot>
)";
  return urdf;
}

std::shared_ptr<fcl::CollisionGeometryd> solidGeometry(const Shape& s) {
  if (s.type != ShapeType::Convex) return test::fclGeometry(s);
  // Solid, as the engine's model is (fclGeometry() makes a surface mesh).
  const auto& p = *s.polytope;
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(p.vertices().begin(), p.vertices().end());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& t : p.triangles()) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(p.triangles().size()), faces);
}

}  // namespace meshes

TEST(DistanceEngine, MeshesAndConvexObstaclesKeepTheSphereModelsGuarantee) {
  std::mt19937_64 rng(1212);
  const std::string dir = (std::filesystem::temp_directory_path() / ("safeplan_meshes_" + std::to_string(::getpid()))).string();
  const RobotModel model = RobotModel::fromUrdfFile(meshes::writeRobot(dir, rng));
  const JointGroup group(model, "base", {"fore"});
  const double tolerance = 0.01;
  constexpr int kScenes = 20;
  constexpr int kConfigurationsPerScene = 500;  // 10,000 configurations
  std::size_t pairs = 0, colliding = 0, near = 0, convex_pairs = 0, self_contacts = 0, self_pairs_seen = 0;
  std::size_t proven_states = 0, clear_states = 0;
  double worst_gap = 0.0, worst_excess = -1.0;
  const auto& links = model.links();
  for (int scene = 0; scene < kScenes; ++scene) {
    std::vector<Obstacle> obstacles;
    std::uniform_real_distribution<double> size(0.03, 0.25);
    for (int i = 0; i < 6; ++i) {
      Obstacle o;
      o.name = "obstacle_" + std::to_string(i);
      switch (i % 5) {
        case 0: o.shape = Shape::box(Eigen::Vector3d(size(rng), size(rng), size(rng))); break;
        case 1: o.shape = Shape::sphere(0.5 * size(rng)); break;
        case 2: o.shape = Shape::cylinder(0.5 * size(rng), 2.0 * size(rng)); break;
        case 3: o.shape = Shape::capsule(0.5 * size(rng), 2.0 * size(rng)); break;
        default:
          o.shape = Shape::convex(ConvexPolytope::hullOf(
              meshes::randomCloud(rng, 16, Eigen::Vector3d(size(rng), size(rng), size(rng)))));
          break;
      }
      o.root_T_obstacle = test::randomPose(rng, Eigen::Vector3d(-0.8, -0.8, 0.0), Eigen::Vector3d(0.8, 0.8, 1.2));
      obstacles.push_back(o);
    }
    DistanceEngineOptions options;
    options.sphere_tolerance = tolerance;
    const DistanceEngine engine(model, group, obstacles, {}, options);
    if (scene == 0) {
      std::printf("mesh robot: %zu spheres over %zu slots, %zu self pairs, loop %s\n", engine.sphereCount(),
                  engine.linkSlots().size(), engine.selfCollisionPairs().size(), engine.sphereLoopName());
    }
    const auto ws = engine.makeWorkspace();
    DistanceReport fast, exact;
    std::vector<double> bounds;
    for (int c = 0; c < kConfigurationsPerScene; ++c) {
      const Eigen::VectorXd q = test::randomConfiguration(group, rng);
      engine.obstacleDistances(q.data(), DistanceModel::Spheres, *ws, fast);
      engine.obstacleDistances(q.data(), DistanceModel::Exact, *ws, exact);
      engine.obstacleDistanceBounds(q.data(), *ws, bounds);
      // The validity-only screen (issue 15): a proof only where the sphere model finds no
      // contact, and a proof wherever every pair keeps 2 cm (its enclosing spheres then settle
      // the far pairs and its descents the near ones).
      const bool proven = engine.provesObstaclesApart(q.data(), *ws);
      if (proven) {
        ASSERT_FALSE(fast.in_collision) << "a proof of freedom at a contact of the sphere model: scene " << scene;
        ++proven_states;
      }
      if (fast.min_distance > 0.02) {
        ++clear_states;
        ASSERT_TRUE(proven) << "no proof with every pair 2 cm apart: scene " << scene << " configuration " << c;
      }
      for (std::size_t i = 0; i < fast.pair_distance.size(); ++i) {
        const double f = fast.pair_distance[i], e = exact.pair_distance[i];
        const bool convex = obstacles[i % obstacles.size()].shape.type == ShapeType::Convex;
        ++pairs;
        convex_pairs += convex ? 1 : 0;
        // FCL's GJK on convex objects stops within its tolerance: a little slack for those.
        const double slack = convex ? 1e-6 : 1e-9;
        ASSERT_LE(bounds[i], std::max(e, 0.0) + slack) << "a bound above the exact distance: scene " << scene;
        if (e <= 0.0) {
          ++colliding;
          ASSERT_LE(f, slack) << "scene " << scene << " configuration " << c << " pair " << i;
          continue;
        }
        if (e < 0.05) ++near;
        worst_excess = std::max(worst_excess, f - e);
        worst_gap = std::max(worst_gap, e - f);
        ASSERT_LE(f, e + slack) << "fast distance exceeds exact: scene " << scene << " pair " << i;
        // The lower side: exact - tolerance <= spheres (FCL's convex distance by libccd,
        // fcl_shapes.hpp says why).
        ASSERT_LE(e - f, tolerance + slack) << "fast distance too small: scene " << scene << " pair " << i;
      }
      // Self-collision against FCL on the test's own objects; the bounds never above FCL's
      // distance.
      Eigen::VectorXd all = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints().size()));
      for (std::size_t j = 0; j < group.dof(); ++j) all[group.modelJointIndices()[j]] = q[static_cast<Eigen::Index>(j)];
      std::vector<Eigen::Isometry3d> poses;
      model.computeLinkPoses(all, poses);
      bool expected = false;
      // The validity-only proofs' first look at every pair (issue 15): lower bounds too, each
      // in its own pair's place.
      std::vector<double> screen(engine.selfCollisionPairs().size());
      engine.selfPairScreenBounds(q.data(), *ws, screen.data());
      for (std::size_t p = 0; p < engine.selfCollisionPairs().size(); ++p) {
        const auto [la, lb] = engine.selfCollisionPairs()[p];
        double distance = std::numeric_limits<double>::infinity();
        bool contact = false;
        for (const auto& pa : links[static_cast<std::size_t>(la)].collisions) {
          for (const auto& pb : links[static_cast<std::size_t>(lb)].collisions) {
            const fcl::CollisionObjectd oa(meshes::solidGeometry(pa.shape), poses[static_cast<std::size_t>(la)] * pa.link_T_shape);
            const fcl::CollisionObjectd ob(meshes::solidGeometry(pb.shape), poses[static_cast<std::size_t>(lb)] * pb.link_T_shape);
            fcl::CollisionRequestd creq;
            // libccd's GJK (the default) reports convex pairs apart by a centimetre and more
            // as colliding, against FCL's own distance and the spheres' certified bound: the
            // independent solver.
            creq.gjk_solver_type = fcl::GST_INDEP;
            fcl::CollisionResultd cres;
            fcl::collide(&oa, &ob, creq, cres);
            contact = contact || cres.isCollision();
            fcl::DistanceRequestd dreq;
            dreq.gjk_solver_type = fcl::GST_INDEP;
            dreq.distance_tolerance = 1e-10;
            fcl::DistanceResultd dres;
            fcl::distance(&oa, &ob, dreq, dres);
            distance = std::min(distance, dres.min_distance);
          }
        }
        expected = expected || contact;
        ++self_pairs_seen;
        const double bound = engine.selfPairDistanceBound(q.data(), p, *ws);
        // Refined only as far as asked (issue 15): every answer stays a lower bound with the
        // exact verdict, and one that is not above what was asked is the tightest.
        const double tightest = engine.selfPairDistanceBound(q.data(), p, *ws, 1e9);
        for (const double need : {0.01, 0.05, 0.3}) {
          const double asked = engine.selfPairDistanceBound(q.data(), p, *ws, need);
          ASSERT_EQ(asked <= 0.0, bound <= 0.0) << "self pair " << p << " need " << need << " scene " << scene;
          if (!contact) {
            ASSERT_LE(asked, distance + 1e-6) << "self pair " << p << " need " << need << " scene " << scene;
          }
          if (asked <= need) {
            ASSERT_EQ(asked, tightest) << "self pair " << p << " need " << need << " scene " << scene;
          }
        }
        ASSERT_LE(screen[p], contact ? 0.0 : distance + 1e-6) << "screen of self pair " << p << " scene " << scene;
        if (contact) {
          ++self_contacts;
          ASSERT_LE(bound, 0.0) << "self pair " << p << " (" << links[static_cast<std::size_t>(la)].name
                                << ", " << links[static_cast<std::size_t>(lb)].name << ") scene " << scene
                                << " FCL distance " << distance;
        } else {
          ASSERT_LE(bound, distance + 1e-6) << "self pair " << p << " (" << links[static_cast<std::size_t>(la)].name
                                            << ", " << links[static_cast<std::size_t>(lb)].name << ") scene " << scene;
        }
      }
      ASSERT_EQ(engine.selfCollision(q.data(), *ws), expected) << "scene " << scene << " configuration " << c;
    }
  }
  std::filesystem::remove_all(dir);
  EXPECT_GT(colliding, pairs / 200);
  EXPECT_GT(near, pairs / 200);
  EXPECT_GT(convex_pairs, pairs / 10);
  EXPECT_GT(self_contacts, 0u);
  EXPECT_LT(self_contacts, self_pairs_seen);
  EXPECT_GT(clear_states, static_cast<std::size_t>(kScenes * kConfigurationsPerScene / 20));
  std::printf("pairs %zu (convex %zu), colliding %zu, within 5 cm %zu, max(fast-exact) %.3g, max(exact-fast) %.4f; "
              "self pairs %zu, in contact %zu; states proven free by the screen %zu (every pair 2 cm apart: %zu)\n",
              pairs, convex_pairs, colliding, near, worst_excess, worst_gap, self_pairs_seen, self_contacts, proven_states,
              clear_states);
}


// The exact model's distance to a convex polytope, against a reference written here from first
// principles: two disjoint convex solids are as far apart as their surfaces, and two triangle
// meshes' distance is the least over triangle pairs of the least of the six point-triangle
// and nine segment-segment distances.
namespace reference {

using V = Eigen::Vector3d;

double pointTriangle2(const V& p, const V& a, const V& b, const V& c) {
  // Minimises |p - (a + s (b - a) + t (c - a))|^2 over the triangle: the face when the
  // projection falls inside, else the nearest of the three edges.
  const V ab = b - a, ac = c - a, n = ab.cross(ac);
  const double n2 = n.squaredNorm();
  const V q = p - n * (n.dot(p - a) / n2);  // projection onto the plane
  const double u = n.dot((b - q).cross(c - q)) / n2, v = n.dot((c - q).cross(a - q)) / n2;
  if (u >= 0.0 && v >= 0.0 && u + v <= 1.0) return (p - q).squaredNorm();
  auto edge = [&](const V& e0, const V& e1) {
    const double t = std::clamp((p - e0).dot(e1 - e0) / (e1 - e0).squaredNorm(), 0.0, 1.0);
    return (p - (e0 + t * (e1 - e0))).squaredNorm();
  };
  return std::min({edge(a, b), edge(b, c), edge(c, a)});
}

double segmentSegment2(const V& p0, const V& p1, const V& q0, const V& q1) {
  // The closest points of two segments: the interior solution when it lies in both, else the
  // best of the four end points projected onto the other segment.
  auto toSegment = [](const V& x, const V& a, const V& b) {
    const double t = std::clamp((x - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    return (x - (a + t * (b - a))).squaredNorm();
  };
  double best = std::min({toSegment(p0, q0, q1), toSegment(p1, q0, q1), toSegment(q0, p0, p1), toSegment(q1, p0, p1)});
  const V d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), b = d1.dot(d2), c = d1.dot(r), f = d2.dot(r);
  const double den = a * e - b * b;
  if (den > 1e-18 * a * e) {
    const double s = (b * f - c * e) / den, t = (a * f - b * c) / den;
    if (s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0) best = std::min(best, (p0 + s * d1 - (q0 + t * d2)).squaredNorm());
  }
  return best;
}

// Distance between the surfaces of two polytopes, each placed by its pose.
double surfaceDistance(const ConvexPolytope& A, const Eigen::Isometry3d& root_T_a, const ConvexPolytope& B,
                       const Eigen::Isometry3d& root_T_b) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& ta : A.triangles()) {
    const V a[3] = {root_T_a * A.vertices()[ta[0]], root_T_a * A.vertices()[ta[1]], root_T_a * A.vertices()[ta[2]]};
    for (const auto& tb : B.triangles()) {
      const V b[3] = {root_T_b * B.vertices()[tb[0]], root_T_b * B.vertices()[tb[1]], root_T_b * B.vertices()[tb[2]]};
      for (int i = 0; i < 3; ++i) {
        best = std::min({best, pointTriangle2(a[i], b[0], b[1], b[2]), pointTriangle2(b[i], a[0], a[1], a[2])});
        for (int j = 0; j < 3; ++j) best = std::min(best, segmentSegment2(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3]));
      }
    }
  }
  return std::sqrt(best);
}

}  // namespace reference

TEST(DistanceEngine, ExactDistancesToAConvexPolytopeMatchATriangleByTriangleReference) {
  // The torso piece is the link (its mesh file read where ../shared has it), a box the
  // obstacle: with FCL's own GJK, this order gave distances up to 1.66 mm too long.
  const std::string mesh = test::sourcePath("../shared/reference/baxter/vamp-model/meshes/torso/base_link_collision_1.stl");
  const std::string dir = (std::filesystem::temp_directory_path() / ("safeplan_exact_convex_" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/piece.urdf") << R"(<robot name="piece">
  <link name="base"/>
  <link name="piece"><collision><geometry><mesh filename=")" << mesh << R"("/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="piece"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
)";
  const RobotModel model = RobotModel::fromUrdfFile(dir + "/piece.urdf");
  std::filesystem::remove_all(dir);
  const JointGroup group(model, "base", {"piece"});
  const ConvexPolytope& piece = *model.links()[static_cast<std::size_t>(model.linkIndex("piece"))].collisions[0].shape.polytope;
  const Eigen::Vector3d half(0.05, 0.1, 0.025);
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1 ? half.x() : -half.x(), i & 2 ? half.y() : -half.y(), i & 4 ? half.z() : -half.z());
  const auto box = ConvexPolytope::hullOf(corners);
  Obstacle o;
  o.name = "box";
  o.shape = Shape::box(2.0 * half);
  DistanceEngine engine(model, group, {o}, {});
  const auto ws = engine.makeWorkspace();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int separated = 0;
  double worst = 0.0;
  for (int i = 0; i < 600; ++i) {
    Eigen::Isometry3d root_T_box = Eigen::Isometry3d::Identity();
    root_T_box.translation() = Eigen::Vector3d(u(rng) * 0.6, u(rng) * 0.6, 0.3 + u(rng) * 0.6);
    root_T_box.linear() = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    engine.setObstaclePoses({root_T_box});
    const double q = 3.0 * u(rng);
    const double exact = engine.pairDistance(&q, 0, 0, DistanceModel::Exact, *ws);
    Eigen::Isometry3d root_T_piece = Eigen::Isometry3d::Identity();
    root_T_piece.linear() = Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const double ref = reference::surfaceDistance(piece, root_T_piece, *box, root_T_box);
    if (exact <= 0.0 || ref < 1e-3) continue;  // in contact, or too near to tell a surface from a solid
    ++separated;
    worst = std::max(worst, std::abs(exact - ref));
    ASSERT_NEAR(exact, ref, 1e-6) << "pose " << i;
  }
  EXPECT_GT(separated, 300);
  std::printf("%d separated poses, largest |exact - reference| %.2e m\n", separated, worst);
}

}  // namespace
}  // namespace safeplan
