// Continuous clearance of straight joint-space segments (Appendix A): the motion bound,
// Eq. 12 against dense sampling, and free segments checked densely with exact FCL.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <tuple>

#include "safeplan/safety/clearance.hpp"
#include "safeplan/model/self_collision.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

using RightArm = test::BaxterRightArm;

// A segment of joint-space length `length` from a random state, kept within the limits.
std::pair<Eigen::VectorXd, Eigen::VectorXd> randomSegment(const JointGroup& g, std::mt19937_64& rng, double length) {
  const Eigen::VectorXd qa = test::randomConfiguration(g, rng);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd dir(qa.size());
  for (Eigen::Index i = 0; i < dir.size(); ++i) dir[i] = n(rng);
  Eigen::VectorXd qb = qa + length * dir.normalized();
  qb = qb.cwiseMax(g.lowerLimits()).cwiseMin(g.upperLimits());
  return {qa, qb};
}

// Random points of a primitive, in its own frame (surface and inside).
Eigen::Vector3d randomPointOf(const Shape& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  switch (s.type) {
    case ShapeType::Box: return Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(0.5 * s.size);
    case ShapeType::Sphere: return s.radius * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    case ShapeType::Cylinder:
    case ShapeType::Capsule: {
      const double a = 3.14159265358979 * u(rng);
      return Eigen::Vector3d(s.radius * std::cos(a), s.radius * std::sin(a), 0.5 * s.length * u(rng));
    }
    case ShapeType::Convex: {  // a vertex: the points farthest out
      const auto& v = s.polytope->vertices();
      return v[static_cast<std::size_t>(0.5 * (u(rng) + 1.0) * static_cast<double>(v.size() - 1) + 0.5)];
    }
  }
  return Eigen::Vector3d::Zero();
}

TEST(MotionBound, BoundsTheDisplacementOfEveryPointOfEveryLink) {
  const RightArm b;
  const DistanceEngine engine(b.model, b.group, {}, b.exemptions);
  GroupKinematics fk(b.model, b.group);
  std::mt19937_64 rng(11);
  double tightest = 0.0;  // largest observed displacement / bound
  for (int trial = 0; trial < 300; ++trial) {
    const auto [qa, qb] = randomSegment(b.group, rng, trial % 3 == 0 ? 2.0 : 0.2);
    for (std::size_t s = 0; s < engine.linkSlots().size(); ++s) {
      const int li = engine.linkSlots()[s];
      const double lambda = engine.motionBound(s, qa.data(), qb.data());
      const auto& prims = b.model.links()[static_cast<std::size_t>(li)].collisions;
      std::vector<Eigen::Vector3d> points;  // link frame
      for (const auto& p : prims)
        for (int k = 0; k < 20; ++k) points.push_back(p.link_T_shape * randomPointOf(p.shape, rng));
      fk.setConfiguration(qa);
      std::vector<Eigen::Vector3d> start;
      for (const auto& p : points) start.push_back(fk.rootTLink(li) * p);
      for (int step = 1; step <= 20; ++step) {
        const double t = step / 20.0;
        fk.setConfiguration(Eigen::VectorXd(qa + t * (qb - qa)));
        for (std::size_t k = 0; k < points.size(); ++k) {
          const double moved = (fk.rootTLink(li) * points[k] - start[k]).norm();
          ASSERT_LE(moved, t * lambda + 1e-12) << "slot " << s << " trial " << trial;
          if (lambda > 0) tightest = std::max(tightest, moved / (t * lambda));
        }
      }
    }
  }
  EXPECT_GT(tightest, 0.3);  // the bound is not uselessly loose
}

// A self pair's bound is on their relative motion: no distance between a point of one link
// and a point of the other changes by more than t * lambda along the segment, though both
// links may move far more; joints above both links do not count, and links with no group
// joint between them (the hand, its gripper and fingers) are no pair at all.
TEST(MotionBound, ASelfPairsBoundIsOnTheRelativeMotionOfItsLinks) {
  const RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  const JointGroup group(model, "base", {"right_gripper", "left_gripper"});
  const DistanceEngine engine(model, group, {}, loadSelfCollisionExemptions(test::baxterExemptions(), model));
  GroupKinematics fk(model, group);
  const auto& pairs = engine.selfCollisionPairs();
  const int hand = model.linkIndex("right_hand"), gripper = model.linkIndex("right_gripper_base");
  const int finger = model.linkIndex("r_gripper_l_finger"), forearm = model.linkIndex("right_lower_forearm");
  const int wrist = model.linkIndex("right_wrist");
  auto index_of = [&](int a, int b) {
    const auto it = std::find(pairs.begin(), pairs.end(), std::make_pair(std::min(a, b), std::max(a, b)));
    return it == pairs.end() ? -1 : static_cast<int>(it - pairs.begin());
  };
  EXPECT_EQ(index_of(hand, gripper), -1);
  EXPECT_EQ(index_of(hand, finger), -1);
  EXPECT_EQ(index_of(wrist, finger), -1);  // the hand is fixed to the wrist, w2 turns the wrist
  const int forearm_finger = index_of(forearm, finger);
  ASSERT_GE(forearm_finger, 0);
  // Only right_s0 moves: the forearm and the finger turn together.
  Eigen::VectorXd qa = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(group.dof())), qb = qa;
  qb[group.indexOf("right_s0")] = 1.0;
  EXPECT_EQ(engine.selfPairMotionBound(static_cast<std::size_t>(forearm_finger), qa.data(), qb.data()), 0.0);
  qb[group.indexOf("right_w2")] = 0.5;
  EXPECT_GT(engine.selfPairMotionBound(static_cast<std::size_t>(forearm_finger), qa.data(), qb.data()), 0.0);

  std::mt19937_64 rng(21);
  std::vector<std::vector<Eigen::Vector3d>> points(model.links().size());  // link frame
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    for (const auto& p : model.links()[l].collisions)
      for (int k = 0; k < 6; ++k) points[l].push_back(p.link_T_shape * randomPointOf(p.shape, rng));
  }
  double tightest = 0.0;
  std::vector<double> all(pairs.size());
  for (int trial = 0; trial < 60; ++trial) {
    const auto [qa2, qb2] = randomSegment(group, rng, trial % 2 == 0 ? 1.0 : 0.1);
    // The self proof's lambdas, all pairs in one call, are the single-pair ones (the same
    // terms in the same order; only a fused multiply-add may round differently).
    engine.selfPairMotionBounds(qa2.data(), qb2.data(), all.data());
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const double one = engine.selfPairMotionBound(p, qa2.data(), qb2.data());
      ASSERT_NEAR(all[p], one, 1e-14 * (1.0 + one)) << "pair " << p << " trial " << trial;
    }
    fk.setConfiguration(qa2);
    std::vector<Eigen::Isometry3d> at_a;
    for (std::size_t l = 0; l < model.links().size(); ++l) at_a.push_back(fk.rootTLink(static_cast<int>(l)));
    for (int step = 1; step <= 8; ++step) {
      const double t = step / 8.0;
      fk.setConfiguration(Eigen::VectorXd(qa2 + t * (qb2 - qa2)));
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        const double lambda = engine.selfPairMotionBound(p, qa2.data(), qb2.data());
        const auto [a, b] = pairs[p];
        for (const auto& pa : points[static_cast<std::size_t>(a)]) {
          for (const auto& pb : points[static_cast<std::size_t>(b)]) {
            const double before = (at_a[static_cast<std::size_t>(a)] * pa - at_a[static_cast<std::size_t>(b)] * pb).norm();
            const double after = (fk.rootTLink(a) * pa - fk.rootTLink(b) * pb).norm();
            ASSERT_LE(std::abs(after - before), t * lambda + 1e-12) << "pair " << p << " trial " << trial;
            if (lambda > 0) tightest = std::max(tightest, std::abs(after - before) / (t * lambda));
          }
        }
      }
    }
  }
  EXPECT_GT(tightest, 0.2);  // the bound is not uselessly loose
}

// The sub-intervals the proofs visit (and some others) of [0, 1].
const std::vector<std::pair<double, double>> kIntervals = {{0.0, 1.0},   {0.0, 0.5},     {0.5, 1.0},   {0.25, 0.5},
                                                           {0.75, 1.0},  {0.125, 0.25},  {0.3, 0.9},   {0.0, 0.0625},
                                                           {0.9375, 1.0}, {0.40625, 0.4375}};

// SegmentTravel (issue 15): Eq. 10 with each joint's lever taken from the configurations at the
// ends. It bounds the path, not only the displacement, of every point of every link on every
// sub-interval, and it is tighter than Eq. 10's lambda where the levers are shorter than
// their worst case (a roll joint's axis runs along the limb).
TEST(MotionBound, TheTravelSharpenedByTheEndsBoundsEveryPointsPathOnEverySubInterval) {
  const RightArm b;
  const DistanceEngine engine(b.model, b.group, {}, b.exemptions);
  auto ws = engine.makeWorkspace();
  GroupKinematics fk(b.model, b.group);
  const std::size_t dof = b.group.dof(), n_slots = engine.linkSlots().size();
  std::vector<double> axis_a(n_slots * dof), axis_b(n_slots * dof);
  std::mt19937_64 rng(13);
  std::vector<double> ratios;  // travel over [0, 1] / lambda
  double tightest = 0.0;       // largest observed path / travel
  for (int trial = 0; trial < 200; ++trial) {
    const auto [qa, qb] = randomSegment(b.group, rng, trial % 3 == 0 ? 2.0 : 0.4);
    engine.axisDistances(qa.data(), *ws, axis_a.data());
    engine.axisDistances(qb.data(), *ws, axis_b.data());
    for (std::size_t s = 0; s < n_slots; ++s) {
      const int li = engine.linkSlots()[s];
      const SegmentTravel travel = engine.slotTravel(s, qa.data(), qb.data(), axis_a.data(), axis_b.data());
      const double lambda = engine.motionBound(s, qa.data(), qb.data());
      ASSERT_NEAR(travel.lambda, lambda, 1e-12);
      ASSERT_LE(travel.over(0.0, 1.0), lambda + 1e-12);
      if (lambda > 0.0) ratios.push_back(travel.over(0.0, 1.0) / lambda);
      std::vector<Eigen::Vector3d> points;  // link frame
      for (const auto& p : b.model.links()[static_cast<std::size_t>(li)].collisions)
        for (int k = 0; k < 8; ++k) points.push_back(p.link_T_shape * randomPointOf(p.shape, rng));
      for (const auto& [ta, tb] : kIntervals) {
        std::vector<double> path(points.size(), 0.0);
        std::vector<Eigen::Vector3d> last;
        for (int step = 0; step <= 32; ++step) {
          const double t = ta + (tb - ta) * step / 32.0;
          fk.setConfiguration(Eigen::VectorXd(qa + t * (qb - qa)));
          for (std::size_t k = 0; k < points.size(); ++k) {
            const Eigen::Vector3d p = fk.rootTLink(li) * points[k];
            if (step > 0) path[k] += (p - last[k]).norm();
            if (step == 0) last.push_back(p); else last[k] = p;
          }
        }
        const double bound = travel.over(ta, tb);
        for (double l : path) {
          ASSERT_LE(l, bound + 1e-12) << "slot " << s << " trial " << trial << " [" << ta << ", " << tb << "]";
          if (bound > 0.0) tightest = std::max(tightest, l / bound);
        }
      }
    }
  }
  std::sort(ratios.begin(), ratios.end());
  const double median = ratios[ratios.size() / 2];
  std::cout << "slot travel / lambda: median " << median << ", path / travel at most " << tightest << "\n";
  EXPECT_LT(median, 0.8) << "the ends do not sharpen Eq. 10";
  EXPECT_GT(tightest, 0.5);  // and it is not uselessly loose
}

// The axis distances a slot at a time (axisFrame(), axisRow(); the proofs make only the rows
// their unproven pairs need) are the whole table's, to the bit, and a self pair's travel reads
// only the rows of its own two slots (selfPairSlots()): the others are NaN here.
TEST(MotionBound, AxisRowsASlotAtATimeAreTheWholeTablesAndAPairReadsOnlyItsOwn) {
  const RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  const JointGroup group(model, "base", {"right_gripper", "left_gripper"});
  const DistanceEngine engine(model, group, {}, loadSelfCollisionExemptions(test::baxterExemptions(), model));
  auto ws = engine.makeWorkspace();
  const std::size_t dof = group.dof(), n_slots = engine.linkSlots().size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> whole_a(n_slots * dof), whole_b(n_slots * dof);
  std::vector<JointAxis> axes_a(dof), axes_b(dof);
  std::vector<Eigen::Vector3d> centres_a(n_slots), centres_b(n_slots);
  std::mt19937_64 rng(29);
  for (int trial = 0; trial < 20; ++trial) {
    const auto [qa, qb] = randomSegment(group, rng, 1.0);
    engine.axisDistances(qa.data(), *ws, whole_a.data());
    engine.axisDistances(qb.data(), *ws, whole_b.data());
    engine.axisFrame(qa.data(), *ws, axes_a.data(), centres_a.data());
    engine.axisFrame(qb.data(), *ws, axes_b.data(), centres_b.data());
    std::vector<double> row(dof);
    for (std::size_t s = 0; s < n_slots; ++s) {
      engine.axisRow(s, axes_a.data(), centres_a.data(), row.data());
      for (std::size_t j = 0; j < dof; ++j) ASSERT_EQ(row[j], whole_a[s * dof + j]) << "slot " << s << " joint " << j;
    }
    for (std::size_t p = 0; p < engine.selfCollisionPairs().size(); ++p) {
      std::vector<double> own_a(n_slots * dof, nan), own_b(n_slots * dof, nan);
      const auto [sa, sb] = engine.selfPairSlots(p);
      for (const int s : {sa, sb}) {
        if (s < 0) continue;
        const auto at = static_cast<std::size_t>(s) * dof;
        engine.axisRow(static_cast<std::size_t>(s), axes_a.data(), centres_a.data(), own_a.data() + at);
        engine.axisRow(static_cast<std::size_t>(s), axes_b.data(), centres_b.data(), own_b.data() + at);
      }
      const SegmentTravel whole = engine.selfPairTravel(p, qa.data(), qb.data(), whole_a.data(), whole_b.data());
      const SegmentTravel own = engine.selfPairTravel(p, qa.data(), qb.data(), own_a.data(), own_b.data());
      ASSERT_EQ(own.from_a, whole.from_a) << "pair " << p;
      ASSERT_EQ(own.from_b, whole.from_b) << "pair " << p;
    }
  }
}

// The same for self pairs, relative: no distance between a point of one link and a point of
// the other changes by more than the pair's travel over any sub-interval; both arms, so that
// joints on two branches and links fixed to the base (torso, head) both occur.
TEST(MotionBound, ASelfPairsTravelBoundsTheChangeOfEveryDistanceOnEverySubInterval) {
  const RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  const JointGroup group(model, "base", {"right_gripper", "left_gripper"});
  const DistanceEngine engine(model, group, {}, loadSelfCollisionExemptions(test::baxterExemptions(), model));
  auto ws = engine.makeWorkspace();
  GroupKinematics fk(model, group);
  const auto& pairs = engine.selfCollisionPairs();
  const std::size_t dof = group.dof(), n_slots = engine.linkSlots().size();
  std::vector<double> axis_a(n_slots * dof), axis_b(n_slots * dof);
  std::mt19937_64 rng(23);
  std::vector<std::vector<Eigen::Vector3d>> points(model.links().size());  // link frame
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    for (const auto& p : model.links()[l].collisions)
      for (int k = 0; k < 4; ++k) points[l].push_back(p.link_T_shape * randomPointOf(p.shape, rng));
  }
  std::vector<double> ratios;
  for (int trial = 0; trial < 30; ++trial) {
    const auto [qa, qb] = randomSegment(group, rng, trial % 2 == 0 ? 1.0 : 0.4);
    engine.axisDistances(qa.data(), *ws, axis_a.data());
    engine.axisDistances(qb.data(), *ws, axis_b.data());
    std::vector<std::vector<Eigen::Isometry3d>> poses;  // at t = k / 16
    for (int k = 0; k <= 16; ++k) {
      fk.setConfiguration(Eigen::VectorXd(qa + (k / 16.0) * (qb - qa)));
      poses.push_back(fk.rootTLinks());
    }
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const SegmentTravel travel = engine.selfPairTravel(p, qa.data(), qb.data(), axis_a.data(), axis_b.data());
      const double lambda = engine.selfPairMotionBound(p, qa.data(), qb.data());
      ASSERT_NEAR(travel.lambda, lambda, 1e-12);
      if (lambda > 0.0) ratios.push_back(travel.over(0.0, 1.0) / lambda);
      const auto [a, b] = pairs[p];
      for (const auto& pa : points[static_cast<std::size_t>(a)]) {
        for (const auto& pb : points[static_cast<std::size_t>(b)]) {
          auto distance = [&](int k) {
            const auto& at = poses[static_cast<std::size_t>(k)];
            return (at[static_cast<std::size_t>(a)] * pa - at[static_cast<std::size_t>(b)] * pb).norm();
          };
          for (int ka = 0; ka < 16; ka += 3) {
            for (int kb = ka + 1; kb <= 16; kb += 2) {
              ASSERT_LE(std::abs(distance(kb) - distance(ka)), travel.over(ka / 16.0, kb / 16.0) + 1e-12)
                  << "pair " << p << " trial " << trial;
            }
          }
        }
      }
    }
  }
  std::sort(ratios.begin(), ratios.end());
  std::cout << "self pair travel / lambda: median " << ratios[ratios.size() / 2] << "\n";
  EXPECT_LT(ratios[ratios.size() / 2], 0.8) << "the ends do not sharpen Eq. 10";
}

// The weighted minimum of the distance model over the segment, by dense sampling, and the
// most any link moves between two samples (for the sampling gap).
struct Sampled {
  double weighted_min = std::numeric_limits<double>::infinity();
  double raw_min = std::numeric_limits<double>::infinity();
  double gap = 0.0;
};
Sampled sample(const DistanceEngine& engine, DistanceModel model, const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
               int n) {
  auto ws = engine.makeWorkspace();
  Sampled out;
  for (int i = 0; i <= n; ++i) {
    const Eigen::VectorXd q = qa + (static_cast<double>(i) / n) * (qb - qa);
    // pairDistance(): the distance model in double precision, which Eq. 12 refers to
    // (obstacleDistances() may be up to twice its single-precision margin lower).
    for (std::size_t s = 0; s < engine.linkSlots().size(); ++s) {
      for (std::size_t o = 0; o < engine.obstacles().size(); ++o) {
        const double d = engine.pairDistance(q.data(), s, o, model, *ws);
        out.weighted_min = std::min(out.weighted_min, d * engine.obstacles()[o].weight);
        out.raw_min = std::min(out.raw_min, d);
      }
    }
  }
  for (std::size_t s = 0; s < engine.linkSlots().size(); ++s) {
    out.gap = std::max(out.gap, engine.motionBound(s, qa.data(), qb.data()) / (2.0 * n));
  }
  return out;
}

std::vector<Obstacle> randomScene(std::mt19937_64& rng, int count) {
  auto obstacles = test::randomObstacles(rng, count);
  std::uniform_int_distribution<int> cat(0, 3);
  for (auto& o : obstacles) {
    o.category = static_cast<ObstacleCategory>(cat(rng));
    o.weight = defaultWeight(o.category);
  }
  return obstacles;
}

TEST(SegmentClearance, Equation12HoldsAgainstDenseSamplingOn10000Segments) {
  const RightArm b;
  std::mt19937_64 rng(12);
  const double epsilon = 0.01;
  int free_segments = 0, collisions = 0, close = 0, proven_near_contact = 0;
  constexpr int kScenes = 50, kSegmentsPerScene = 200, kSamples = 64;
  for (int scene = 0; scene < kScenes; ++scene) {
    const DistanceEngine engine(b.model, b.group, randomScene(rng, 4), b.exemptions);
    const SegmentClearance clearance(engine, {epsilon, DistanceModel::Spheres});
    const auto ws = clearance.makeWorkspace();
    for (int k = 0; k < kSegmentsPerScene; ++k) {
      const auto [qa, qb] = randomSegment(b.group, rng, 0.2);
      const ClearanceResult r = clearance.evaluate(qa.data(), qb.data(), *ws);
      const Sampled s = sample(engine, DistanceModel::Spheres, qa, qb, kSamples);
      // The validity-only check agrees with the clearance's verdict on every segment.
      ASSERT_EQ(clearance.obstacleFree(qa.data(), qb.data(), *ws), !r.collision) << "scene " << scene << " segment " << k;
      if (r.collision) {
        ++collisions;
        // A collision verdict is a contact of the model, not an estimate <= 0: the sampled
        // minimum is within the sampling gap of 0.
        ASSERT_LE(s.raw_min, s.gap + 1e-9) << "scene " << scene << " segment " << k;
        continue;
      }
      ++free_segments;
      if (r.clearance == 0.0) ++proven_near_contact;
      if (r.weighted_clearance < 0.05) ++close;
      ASSERT_LE(r.weighted_clearance, s.weighted_min + 1e-9) << "scene " << scene << " segment " << k;
      ASSERT_GE(r.weighted_clearance, s.weighted_min - 0.5 * epsilon - s.gap - 1e-9)
          << "scene " << scene << " segment " << k;
      ASSERT_DOUBLE_EQ(r.weighted_clearance, r.clearance * r.weight);
    }
  }
  std::printf("free %d, collision %d, free within 5 cm %d, proven free within epsilon / 2 %d\n", free_segments,
              collisions, close, proven_near_contact);
  EXPECT_GT(proven_near_contact, 0);  // estimates <= 0 on free segments: refined to a proof
  EXPECT_GT(free_segments, 2000);
  EXPECT_GT(collisions, 200);
  EXPECT_GT(close, 200);
}

TEST(SegmentClearance, ExactModelAlsoSatisfiesEquation12) {
  const RightArm b;
  std::mt19937_64 rng(13);
  const double epsilon = 0.01;
  int free_segments = 0;
  for (int scene = 0; scene < 10; ++scene) {
    const DistanceEngine engine(b.model, b.group, randomScene(rng, 3), b.exemptions);
    const SegmentClearance clearance(engine, {epsilon, DistanceModel::Exact});
    const auto ws = clearance.makeWorkspace();
    for (int k = 0; k < 10; ++k) {
      const auto [qa, qb] = randomSegment(b.group, rng, 0.2);
      const ClearanceResult r = clearance.evaluate(qa.data(), qb.data(), *ws);
      if (r.collision) continue;
      ++free_segments;
      const Sampled s = sample(engine, DistanceModel::Exact, qa, qb, 32);
      ASSERT_LE(r.weighted_clearance, s.weighted_min + 1e-6);
      ASSERT_GE(r.weighted_clearance, s.weighted_min - 0.5 * epsilon - s.gap - 1e-6);
    }
  }
  EXPECT_GT(free_segments, 20);
}

TEST(SegmentClearance, FreeSegmentsShowNoContactAt1000StatesUnderExactFcl) {
  const RightArm b;
  std::mt19937_64 rng(14);
  int checked = 0;
  for (int attempt = 0; attempt < 400 && checked < 40; ++attempt) {
    const DistanceEngine engine(b.model, b.group, randomScene(rng, 4), b.exemptions);
    const SegmentClearance clearance(engine);
    const auto ws = clearance.makeWorkspace();
    const auto [qa, qb] = randomSegment(b.group, rng, 0.3);
    const ClearanceResult r = clearance.evaluate(qa.data(), qb.data(), *ws);
    if (r.collision || r.clearance > 0.1) continue;  // the interesting ones pass close by
    ++checked;
    auto dws = engine.makeWorkspace();
    DistanceReport exact;
    for (int i = 0; i < 1000; ++i) {
      const Eigen::VectorXd q = qa + (i / 999.0) * (qb - qa);
      engine.obstacleDistances(q.data(), DistanceModel::Exact, *dws, exact);
      ASSERT_GT(exact.min_distance, 0.0) << "attempt " << attempt << " state " << i;
    }
  }
  EXPECT_EQ(checked, 40);
}

TEST(SegmentClearance, TheHeadIsMoreDangerousThanACloserObject) {
  // Fig. 3: a balloon nearer than a head is still the lesser danger once weighted.
  const RightArm b;
  Eigen::VectorXd neutral(7);
  neutral << 0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0;
  GroupKinematics fk(b.model, b.group);
  fk.setConfiguration(neutral);
  const Eigen::Vector3d gripper = fk.rootTLink(b.model.linkIndex("right_gripper")).translation();
  Obstacle balloon, head;
  balloon.name = "balloon";
  balloon.shape = Shape::sphere(0.1);
  balloon.root_T_obstacle.translation() = gripper + Eigen::Vector3d(0.0, -0.1 - 0.25, 0.0);
  head.name = "head";
  head.category = ObstacleCategory::HumanHead;
  head.weight = defaultWeight(head.category);
  head.shape = Shape::sphere(0.1);
  head.root_T_obstacle.translation() = gripper + Eigen::Vector3d(0.1 + 0.35, 0.0, 0.0);
  const DistanceEngine engine(b.model, b.group, {balloon, head}, b.exemptions);
  const SegmentClearance clearance(engine);
  const auto ws = clearance.makeWorkspace();
  Eigen::VectorXd qb = neutral;
  qb[0] += 0.02;
  const ClearanceResult r = clearance.evaluate(neutral.data(), qb.data(), *ws);
  ASSERT_FALSE(r.collision);
  EXPECT_EQ(engine.obstacles()[static_cast<std::size_t>(r.obstacle)].name, "head");
  EXPECT_DOUBLE_EQ(r.weight, 0.5);
}

TEST(SegmentClearance, NoObstacleAndEndStateCollisions) {
  const RightArm b;
  Eigen::VectorXd qa = Eigen::VectorXd::Zero(7), qb = Eigen::VectorXd::Zero(7);
  qb[3] = 0.5;
  {
    const DistanceEngine engine(b.model, b.group, {}, b.exemptions);
    const SegmentClearance clearance(engine);
    const auto r = clearance.evaluate(qa.data(), qb.data(), *clearance.makeWorkspace());
    EXPECT_FALSE(r.collision);
    EXPECT_TRUE(std::isinf(r.clearance));
    EXPECT_FALSE(r.link_slot.valid());
  }
  {
    GroupKinematics fk(b.model, b.group);
    fk.setConfiguration(qa);
    Obstacle block;
    block.name = "block";
    block.shape = Shape::sphere(0.05);
    block.root_T_obstacle.translation() = fk.rootTLink(b.model.linkIndex("right_hand")).translation();
    const DistanceEngine engine(b.model, b.group, {block}, b.exemptions);
    const SegmentClearance clearance(engine);
    const auto r = clearance.evaluate(qa.data(), qb.data(), *clearance.makeWorkspace());
    EXPECT_TRUE(r.collision);
    EXPECT_GE(r.evaluations, 2u);  // found without evaluating every pair
    EXPECT_LE(r.evaluations, 2 * engine.linkSlots().size());
  }
  const RightArm c;
  const DistanceEngine engine(c.model, c.group, {}, c.exemptions);
  EXPECT_THROW(SegmentClearance(engine, {0.0, DistanceModel::Spheres}), std::invalid_argument);
}

}  // namespace
}  // namespace safeplan

namespace safeplan {
namespace {

// The continuous self-collision guard: a segment it calls free has no self-contact at 200
// evenly spaced states, and it proves most densely free segments.
TEST(SelfCollisionGuard, FreeVerdictsAreSoundOnRandomSegments) {
  const RightArm b;
  const DistanceEngine engine(b.model, b.group, {}, b.exemptions);
  const SegmentClearance clearance(engine);
  const auto ws = clearance.makeWorkspace();
  const auto dws = engine.makeWorkspace();
  std::mt19937_64 rng(15);
  int proven = 0, dense_free = 0, dense_contact = 0;
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 6000; ++k) {
    Eigen::VectorXd qa, qb;
    if (k % 4 == 0) {
      std::tie(qa, qb) = randomSegment(b.group, rng, 0.6);
    } else {
      // Through a state in self-contact, ends on either side of it.
      Eigen::VectorXd mid = test::randomConfiguration(b.group, rng);
      if (!engine.selfCollision(mid.data(), *dws)) continue;
      Eigen::VectorXd dir(7);
      for (Eigen::Index i = 0; i < 7; ++i) dir[i] = n(rng);
      dir = 0.05 * dir.normalized();
      // Walk out of the contact both ways along dir (within the limits).
      auto walk = [&](double sign) {
        Eigen::VectorXd q = mid;
        for (int step = 0; step < 60; ++step) {
          q += sign * dir;
          if ((q.array() < b.group.lowerLimits().array()).any() || (q.array() > b.group.upperLimits().array()).any()) break;
          if (!engine.selfCollision(q.data(), *dws)) return q;
        }
        return mid;
      };
      qa = walk(1.0);
      qb = walk(-1.0);
    }
    if (engine.selfCollision(qa.data(), *dws) || engine.selfCollision(qb.data(), *dws)) continue;
    bool contact = false;
    for (int i = 1; i < 200 && !contact; ++i) {
      const Eigen::VectorXd q = qa + (i / 200.0) * (qb - qa);
      contact = engine.selfCollision(q.data(), *dws);
    }
    const bool free = clearance.selfCollisionFree(qa.data(), qb.data(), *ws);
    if (free) {
      ASSERT_FALSE(contact) << "segment " << k << " called free but has a self-contact";
      ++proven;
    }
    (contact ? dense_contact : dense_free) += 1;
  }
  std::printf("self-collision guard: %d densely free, %d proven free, %d with a contact inside\n", dense_free, proven,
              dense_contact);
  EXPECT_GE(dense_contact, 3);  // ends free, middle in contact: the case the guard is for
  EXPECT_GT(proven, dense_free * 9 / 10);
}

TEST(SelfCollisionGuard, FoldingIntoTheTorsoIsRejected) {
  const RightArm b;
  const DistanceEngine engine(b.model, b.group, {}, b.exemptions);
  const SegmentClearance clearance(engine);
  const auto ws = clearance.makeWorkspace();
  Eigen::VectorXd qa(7), qb(7);
  qa << 0.0, 0.0, 0.9, 1.9, 0.0, -0.2, 0.0;  // free
  qb << 1.2, 0.0, 0.9, 1.9, 0.0, -0.2, 0.0;  // forearm in the chest
  EXPECT_FALSE(clearance.selfCollisionFree(qa.data(), qb.data(), *ws));
  qb << 0.1, 0.0, 0.9, 1.9, 0.0, -0.2, 0.0;
  EXPECT_TRUE(clearance.selfCollisionFree(qa.data(), qb.data(), *ws));
  // Both ends free, a self-contact in between: the first such short segment of a seeded search
  // (a dense check finds the contact), so that the case survives changes to the model.
  const auto dws = engine.makeWorkspace();
  std::mt19937_64 rng(31);
  bool contact = false;
  for (int trial = 0; trial < 20000 && !contact; ++trial) {
    qa = test::randomConfiguration(b.group, rng);
    qb = qa;
    for (Eigen::Index j = 0; j < qb.size(); ++j) {
      qb[j] = std::clamp(qa[j] + std::uniform_real_distribution<double>(-0.3, 0.3)(rng), b.group.lowerLimits()[j],
                         b.group.upperLimits()[j]);
    }
    if (engine.selfCollision(qa.data(), *dws) || engine.selfCollision(qb.data(), *dws)) continue;
    for (int i = 1; i < 200 && !contact; ++i) {
      const Eigen::VectorXd q = qa + (i / 200.0) * (qb - qa);
      contact = engine.selfCollision(q.data(), *dws);
    }
  }
  ASSERT_TRUE(contact);
  EXPECT_FALSE(clearance.selfCollisionFree(qa.data(), qb.data(), *ws));
}

}  // namespace
}  // namespace safeplan

namespace safeplan {
namespace {

// Ranking the pairs by bounds is an optimisation: the result must be the one of Algorithm 4
// with every pair evaluated at both ends, for both distance models.
TEST(SegmentClearance, RankingByBoundsChangesNothingButTheWork) {
  const test::BaxterRightArm b;
  std::mt19937_64 rng(16);
  std::size_t ranked_evaluations = 0, full_evaluations = 0;
  for (int scene = 0; scene < 20; ++scene) {
    const DistanceEngine engine(b.model, b.group, randomScene(rng, 5), b.exemptions);
    for (const DistanceModel model : {DistanceModel::Spheres, DistanceModel::Exact}) {
      const SegmentClearance ranked(engine, {0.01, model, true});
      const SegmentClearance full(engine, {0.01, model, false});
      const auto ws = ranked.makeWorkspace();
      for (int k = 0; k < (model == DistanceModel::Spheres ? 50 : 5); ++k) {
        const auto [qa, qb] = randomSegment(b.group, rng, 0.2);
        const ClearanceResult r = ranked.evaluate(qa.data(), qb.data(), *ws);
        const ClearanceResult f = full.evaluate(qa.data(), qb.data(), *ws);
        ASSERT_EQ(r.collision, f.collision) << "scene " << scene << " segment " << k;
        if (r.collision) continue;
        EXPECT_EQ(r.link_slot, f.link_slot);
        EXPECT_EQ(r.obstacle, f.obstacle);
        // Every pair at the ends comes from obstacleDistances(), within twice its
        // single-precision margin of the double-precision values that ranking uses.
        EXPECT_NEAR(r.weighted_clearance, f.weighted_clearance, 2.0 * engine.singlePrecisionMargin() + 1e-12);
        ranked_evaluations += r.evaluations;
        full_evaluations += f.evaluations;
      }
    }
  }
  EXPECT_LT(ranked_evaluations * 3, full_evaluations);  // the point of ranking
}

}  // namespace
}  // namespace safeplan
