// Self-collision of the project's Baxter model: the standard poses are free, folding the
// forearm into the torso collides, and the bounding-sphere screen never hides a contact.
#include <gtest/gtest.h>

#include <fcl/fcl.h>

#include <atomic>
#include <limits>
#include <random>
#include <thread>

#include "fcl_support.hpp"
#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/model/self_collision.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

struct Pose {
  const char* name;
  double right[7];
  double left[7];
};

// FACTS §5 (order s0, s1, e0, e1, w0, w1, w2).
const Pose kStandardPoses[] = {
    {"zero", {0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0, 0}},
    {"neutral", {0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0}, {0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0}},
    {"untuck", {0.08, -1.0, 1.19, 1.94, -0.67, 1.03, 0.50}, {-0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.50}},
    {"tuck", {1.0, -2.07, -3.0, 2.55, -0.0, 0.01, 0.0}, {-1.0, -2.07, 3.0, 2.55, 0.0, 0.01, 0.0}},
};

const char* kArmJoints[] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};

struct BothArms {
  RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  JointGroup arms{model, "base", {"right_gripper", "left_gripper"}};
  std::vector<SelfCollisionExemption> exemptions = loadSelfCollisionExemptions(test::baxterExemptions(), model);

  Eigen::VectorXd configuration(const Pose& p) const {
    Eigen::VectorXd q(static_cast<Eigen::Index>(arms.dof()));
    for (int i = 0; i < 7; ++i) {
      q[arms.indexOf(std::string("right_") + kArmJoints[i])] = p.right[i];
      q[arms.indexOf(std::string("left_") + kArmJoints[i])] = p.left[i];
    }
    return q;
  }
};

TEST(SelfCollision, ExemptionFileNamesOnlyRealLinksAndKeepsTheForearmChecked) {
  const BothArms b;
  EXPECT_FALSE(b.exemptions.empty());
  for (const auto& e : b.exemptions) EXPECT_FALSE(e.reason.empty()) << e.link_a << " " << e.link_b;
  const DistanceEngine engine(b.model, b.arms, {}, b.exemptions);
  auto checked = [&](const std::string& a, const std::string& c) {
    const int ia = b.model.linkIndex(a), ic = b.model.linkIndex(c);
    for (const auto& [x, y] : engine.selfCollisionPairs())
      if ((x == ia && y == ic) || (x == ic && y == ia)) return true;
    return false;
  };
  EXPECT_TRUE(checked("torso", "right_lower_forearm"));
  EXPECT_TRUE(checked("torso", "right_wrist"));
  EXPECT_TRUE(checked("right_hand", "left_hand"));
  EXPECT_FALSE(checked("torso", "right_upper_shoulder"));  // the s0 column stands on the shoulder piece
  // The real torso pieces leave the s1 housing free (the primitive model's chest box does not).
  EXPECT_TRUE(checked("torso", "right_lower_shoulder"));
  EXPECT_TRUE(checked("head", "right_upper_elbow_visual"));
  EXPECT_TRUE(checked("r_gripper_l_finger", "torso"));
  EXPECT_TRUE(checked("r_gripper_l_finger", "left_hand"));
}

// Issue 2's last item, issue 12: the standard poses of FACTS §5, the shipping pose tuck
// included, are free of self-collision in the complete model (real torso pieces, grippers).
TEST(SelfCollision, StandardPosesZeroNeutralUntuckAndTuckAreFree) {
  const BothArms b;
  const DistanceEngine engine(b.model, b.arms, {}, b.exemptions);
  const auto ws = engine.makeWorkspace();
  for (const Pose& p : kStandardPoses) {
    const Eigen::VectorXd q = b.configuration(p);
    std::string contacts;
    for (const auto& [x, y] : engine.selfCollidingPairs(q.data(), *ws)) {
      contacts += " " + b.model.links()[static_cast<std::size_t>(x)].name + "/" + b.model.links()[static_cast<std::size_t>(y)].name;
    }
    EXPECT_TRUE(contacts.empty()) << p.name << ":" << contacts;
  }
}

// The primitive model keeps its enclosing boxes and head spheres: there tuck reaches 2.7 cm
// into a head sphere, which is why the complete model exists.
TEST(SelfCollision, ThePrimitiveModelsHeadSpheresTouchTheArmsInTuck) {
  const RobotModel model = RobotModel::fromUrdfFile(test::sourcePath("scenarios/robots/baxter/baxter_primitive.urdf"));
  const JointGroup arms(model, "base", {"right_gripper", "left_gripper"});
  const auto exemptions =
      loadSelfCollisionExemptions(test::sourcePath("scenarios/robots/baxter/baxter_primitive.self_collision.yaml"), model);
  const DistanceEngine engine(model, arms, {}, exemptions);
  const auto ws = engine.makeWorkspace();
  Eigen::VectorXd q(static_cast<Eigen::Index>(arms.dof()));
  for (int i = 0; i < 7; ++i) {
    q[arms.indexOf(std::string("right_") + kArmJoints[i])] = kStandardPoses[3].right[i];
    q[arms.indexOf(std::string("left_") + kArmJoints[i])] = kStandardPoses[3].left[i];
  }
  bool head = false;
  for (const auto& [x, y] : engine.selfCollidingPairs(q.data(), *ws)) {
    const std::string a = model.links()[static_cast<std::size_t>(x)].name, c = model.links()[static_cast<std::size_t>(y)].name;
    head = head || a.rfind("collision_head_link", 0) == 0 || c.rfind("collision_head_link", 0) == 0;
  }
  EXPECT_TRUE(head);
}

TEST(SelfCollision, ForearmFoldedIntoTheTorsoCollides) {
  const RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  const JointGroup right(model, "base", {"right_gripper"});
  const auto exemptions = loadSelfCollisionExemptions(test::baxterExemptions(), model);
  const DistanceEngine engine(model, right, {}, exemptions);
  const auto ws = engine.makeWorkspace();
  // Shoulder turned inwards, elbow bent: the forearm and the wrist swing into the chest.
  Eigen::VectorXd q(7);
  q << 1.2, 0.0, 0.9, 1.9, 0.0, -0.2, 0.0;
  ASSERT_TRUE(engine.selfCollision(q.data(), *ws));
  bool forearm_in_torso = false;
  for (const auto& [x, y] : engine.selfCollidingPairs(q.data(), *ws)) {
    const std::string a = model.links()[static_cast<std::size_t>(x)].name;
    const std::string c = model.links()[static_cast<std::size_t>(y)].name;
    const std::string other = a == "torso" ? c : (c == "torso" ? a : "");
    forearm_in_torso = forearm_in_torso || other == "right_lower_forearm" || other == "right_wrist";
  }
  EXPECT_TRUE(forearm_in_torso);
  // The same elbow and wrist with the shoulder turned outwards are free: the contact comes
  // from folding towards the body.
  q << 0.0, 0.0, 0.9, 1.9, 0.0, -0.2, 0.0;
  EXPECT_FALSE(engine.selfCollision(q.data(), *ws));
}

// The engine screens pairs with bounding spheres before asking FCL; an exhaustive FCL
// check of every non-exempt primitive pair must agree at random configurations.
const std::vector<Link>& links(const BothArms& b) { return b.model.links(); }

TEST(SelfCollision, ScreenAgreesWithExhaustiveFcl) {
  const BothArms b;
  const DistanceEngine engine(b.model, b.arms, {}, b.exemptions);
  const auto ws = engine.makeWorkspace();
  std::mt19937_64 rng(7);
  const auto& links = b.model.links();
  // Each primitive's FCL geometry made once (a convex piece's takes its hull's faces).
  std::vector<std::vector<std::shared_ptr<fcl::CollisionGeometryd>>> geometry(links.size());
  for (std::size_t l = 0; l < links.size(); ++l) {
    for (const auto& p : links[l].collisions) geometry[l].push_back(test::fclGeometry(p.shape));
  }
  int collisions = 0;
  constexpr int kSamples = 2000;
  for (int n = 0; n < kSamples; ++n) {
    const Eigen::VectorXd q = test::randomConfiguration(b.arms, rng);
    Eigen::VectorXd all = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(b.model.joints().size()));
    for (std::size_t i = 0; i < b.arms.dof(); ++i) all[b.arms.modelJointIndices()[i]] = q[static_cast<Eigen::Index>(i)];
    std::vector<Eigen::Isometry3d> poses;
    b.model.computeLinkPoses(all, poses);
    bool expected = false;
    for (const auto& [la, lb] : engine.selfCollisionPairs()) {
      const auto a = static_cast<std::size_t>(la), b2 = static_cast<std::size_t>(lb);
      for (std::size_t ia = 0; ia < links[a].collisions.size(); ++ia) {
        for (std::size_t ib = 0; ib < links[b2].collisions.size(); ++ib) {
          const fcl::CollisionObjectd oa(geometry[a][ia], poses[a] * links[a].collisions[ia].link_T_shape);
          const fcl::CollisionObjectd ob(geometry[b2][ib], poses[b2] * links[b2].collisions[ib].link_T_shape);
          fcl::CollisionRequestd req;
          fcl::CollisionResultd res;
          fcl::collide(&oa, &ob, req, res);
          expected = expected || res.isCollision();
        }
      }
    }
    ASSERT_EQ(engine.selfCollision(q.data(), *ws), expected) << "sample " << n;
    collisions += expected ? 1 : 0;
  }
  // Random two-arm configurations collide often enough for the agreement to mean something.
  EXPECT_GT(collisions, kSamples / 20);
  EXPECT_LT(collisions, kSamples);
}

// Issue 15, several states per call: four states in the SIMD lanes of one screen give each
// state the verdict the single-state calls give it, for any count (spare lanes included) and
// with the workspace reused; on both arms (pairs of two moving links) and on the right arm
// alone (pairs against the left arm, torso and head fixed at the reference), among boxes and
// spheres. Fails when every lane reads lane 0's bits (checked).
TEST(SelfCollision, SeveralStatesPerCallGiveTheSingleStateVerdicts) {
  const BothArms b;
  const JointGroup right{b.model, "base", {"right_gripper"}};
  std::mt19937_64 rng(15);
  std::vector<Obstacle> obstacles;
  for (int i = 0; i < 5; ++i) {
    Obstacle o;
    o.name = "obstacle_" + std::to_string(i);
    o.shape = i % 2 ? Shape::sphere(0.06) : Shape::box(Eigen::Vector3d(0.1, 0.2, 0.15));
    o.root_T_obstacle = test::randomPose(rng, Eigen::Vector3d(0.2, -0.9, -0.3), Eigen::Vector3d(1.0, 0.9, 0.9));
    obstacles.push_back(o);
  }
  for (const JointGroup* group : {&b.arms, &right}) {
    const DistanceEngine engine(b.model, *group, obstacles, b.exemptions);
    const auto batch_ws = engine.makeWorkspace();
    const auto single_ws = engine.makeWorkspace();
    const std::size_t dof = group->dof();
    int contacts = 0, apart = 0, states = 0;
    for (std::size_t count : {1, 3, 4, 5, 8, 11, 64}) {
      std::vector<double> qs(count * dof);
      for (std::size_t k = 0; k < count; ++k) {
        const Eigen::VectorXd q = test::randomConfiguration(*group, rng);
        std::copy(q.data(), q.data() + dof, qs.data() + k * dof);
      }
      std::vector<std::uint8_t> has_contact(count, 7), proven(count, 7);
      engine.selfCollisions(qs.data(), count, *batch_ws, has_contact.data());
      engine.provesObstaclesApart(qs.data(), count, *batch_ws, proven.data());
      for (std::size_t k = 0; k < count; ++k) {
        const double* q = qs.data() + k * dof;
        ASSERT_EQ(has_contact[k], engine.selfCollision(q, *single_ws) ? 1 : 0) << "dof " << dof << ", state " << k << " of " << count;
        ASSERT_EQ(proven[k], engine.provesObstaclesApart(q, *single_ws) ? 1 : 0) << "dof " << dof << ", state " << k << " of " << count;
        contacts += has_contact[k];
        apart += proven[k];
        ++states;
      }
    }
    // Both verdicts occur, or the agreement would mean little.
    EXPECT_GT(contacts, states / 20) << dof;
    EXPECT_LT(contacts, states) << dof;
    EXPECT_GT(apart, states / 20) << dof;
    EXPECT_LT(apart, states) << dof;
  }
}

// Issue 15, the pairs that one or two joints move apart, tabulated: everywhere within the
// limits, the screen's bound of such a pair (its table's, where higher than the spheres round
// the trees) is at most the sphere model's own distance, so that the states the table proves
// free the sphere model proves free too; and the tables settle the pairs the first screen
// never does (each arm's lower shoulder against the torso in every state). On both arms and on
// the right arm alone (the left arm fixed at its reference). Fails with the travel from a
// cell's centre to its corners left out of the tables (checked).
TEST(SelfCollision, TabulatedPairsBoundTheSphereModelEverywhereInTheirCells) {
  const BothArms b;
  const JointGroup right{b.model, "base", {"right_gripper"}};
  const auto& links = b.model.links();
  std::mt19937_64 rng(1515);
  for (const JointGroup* group : {&b.arms, &right}) {
    const DistanceEngine engine(b.model, *group, {}, b.exemptions);
    const auto ws = engine.makeWorkspace();
    const auto& pairs = engine.selfCollisionPairs();
    std::vector<std::size_t> tabulated;
    std::size_t lower_shoulders = 0;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      if (!engine.selfPairTabulated(p)) continue;
      tabulated.push_back(p);
      const std::string a = links[static_cast<std::size_t>(pairs[p].first)].name;
      const std::string other = links[static_cast<std::size_t>(pairs[p].second)].name;
      if (a == "torso" && other.find("_lower_shoulder") != std::string::npos) ++lower_shoulders;
    }
    ASSERT_EQ(lower_shoulders, group == &b.arms ? 2u : 1u) << "dof " << group->dof();
    std::vector<double> screen(pairs.size());
    std::vector<std::size_t> settled(pairs.size(), 0);
    constexpr int kStates = 3000;
    for (int n = 0; n < kStates; ++n) {
      const Eigen::VectorXd q = test::randomConfiguration(*group, rng);
      engine.selfPairScreenBounds(q.data(), *ws, screen.data());
      for (const std::size_t p : tabulated) {
        if (!(screen[p] > 0.0)) continue;  // no proof (depths of overlap are not compared)
        // Refined all the way: the smallest sphere distance, or the exact one where they touch.
        const double spheres = engine.selfPairDistanceBound(q.data(), p, *ws, 1e9);
        ASSERT_LE(screen[p], spheres) << links[static_cast<std::size_t>(pairs[p].first)].name << " - "
                                                      << links[static_cast<std::size_t>(pairs[p].second)].name
                                                      << ", state " << n;
        ++settled[p];
      }
    }
    for (const std::size_t p : tabulated) {
      const std::string a = links[static_cast<std::size_t>(pairs[p].first)].name;
      if (a == "torso" && links[static_cast<std::size_t>(pairs[p].second)].name.find("_lower_shoulder") != std::string::npos) {
        EXPECT_GT(settled[p], kStates * 9 / 10) << a << " dof " << group->dof();
      }
    }
  }
}

// A tabulated pair's table proves it apart on a whole joint-space segment only where it is:
// along short and long segments (0.4 to 3 rad) whose ends keep the pair apart, wherever the
// table proves it apart the sphere model keeps it apart at 101 states along the segment; and
// there are such segments on which the pair comes into the spheres' contact between its ends.
// Fails when only the ends' cells are looked at (checked).
TEST(SelfCollision, APairsTableProvesItApartOnlyOnSegmentsWhereItIs) {
  const BothArms b;
  const DistanceEngine engine(b.model, b.arms, {}, b.exemptions);
  const auto ws = engine.makeWorkspace();
  const auto& pairs = engine.selfCollisionPairs();
  const std::size_t dof = b.arms.dof();
  std::mt19937_64 rng(1516);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> at_a(pairs.size()), at_b(pairs.size());
  std::size_t proofs = 0, refused = 0, crossings = 0;  // crossings: segments through a contact
  for (int n = 0; n < 300; ++n) {
    const Eigen::VectorXd qa = test::randomConfiguration(b.arms, rng);
    Eigen::VectorXd dir(static_cast<Eigen::Index>(dof));
    for (Eigen::Index i = 0; i < dir.size(); ++i) dir[i] = gauss(rng);
    const double step = n % 3 == 0 ? 0.4 : n % 3 == 1 ? 2.0 : 3.0;
    const Eigen::VectorXd qb = (qa + step * dir.normalized()).cwiseMax(b.arms.lowerLimits()).cwiseMin(b.arms.upperLimits());
    engine.selfPairScreenBounds(qa.data(), *ws, at_a.data());
    engine.selfPairScreenBounds(qb.data(), *ws, at_b.data());
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      if (!engine.selfPairTabulated(p) || !(at_a[p] > 0.0 && at_b[p] > 0.0)) continue;
      const bool proven = engine.selfPairTableProvesApart(p, qa.data(), qb.data());
      ++(proven ? proofs : refused);
      // Refined all the way (a table's bound is never above 1e9): the spheres' own distance.
      double least = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= 100; ++k) {
        const Eigen::VectorXd q = qa + (static_cast<double>(k) / 100.0) * (qb - qa);
        least = std::min(least, engine.selfPairDistanceBound(q.data(), p, *ws, 1e9));
      }
      ASSERT_TRUE(!proven || least > 0.0) << links(b)[static_cast<std::size_t>(pairs[p].first)].name << " - "
                                          << links(b)[static_cast<std::size_t>(pairs[p].second)].name << ", segment " << n;
    }
  }
  // Segments through the spheres' contacts of a tabulated pair, ends apart: never proven. The
  // contacts found along long segments (random states seldom have one), then segments of
  // 0.4-3 rad through each along the pair's own joints.
  std::vector<std::pair<std::size_t, Eigen::VectorXd>> contacts;
  for (int n = 0; n < 3000 && contacts.size() < 40; ++n) {
    const Eigen::VectorXd qa = test::randomConfiguration(b.arms, rng);
    const Eigen::VectorXd qb = test::randomConfiguration(b.arms, rng);
    for (int k = 0; k <= 40; ++k) {
      const Eigen::VectorXd q = qa + (static_cast<double>(k) / 40.0) * (qb - qa);
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        if (engine.selfPairTabulated(p) && engine.selfPairDistanceBound(q.data(), p, *ws, 0.0) <= 0.0) contacts.emplace_back(p, q);
      }
    }
  }
  ASSERT_GE(contacts.size(), 20u) << "too few contacts of tabulated pairs to test with";
  for (const auto& [p, qc] : contacts) {
    // Along the joints that move the pair's links apart (Eq. 10's relative bound moves with
    // them only): the table's own joints.
    std::vector<Eigen::Index> moving;
    for (std::size_t j = 0; j < dof; ++j) {
      Eigen::VectorXd qj = qc;
      qj[static_cast<Eigen::Index>(j)] += 0.1;
      if (engine.selfPairMotionBound(p, qc.data(), qj.data()) > 0.0) moving.push_back(static_cast<Eigen::Index>(j));
    }
    for (int tries = 0; tries < 60; ++tries) {
      Eigen::VectorXd dir = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof));
      for (const Eigen::Index j : moving) dir[j] = gauss(rng);
      const Eigen::VectorXd half = std::uniform_real_distribution<double>(0.2, 1.5)(rng) * dir.normalized();
      const Eigen::VectorXd qa = qc - half, qb = qc + half;
      if (!((qa.array() >= b.arms.lowerLimits().array()).all() && (qa.array() <= b.arms.upperLimits().array()).all() &&
            (qb.array() >= b.arms.lowerLimits().array()).all() && (qb.array() <= b.arms.upperLimits().array()).all())) {
        continue;  // the contact stays the segment's middle
      }
      engine.selfPairScreenBounds(qa.data(), *ws, at_a.data());
      engine.selfPairScreenBounds(qb.data(), *ws, at_b.data());
      if (!(at_a[p] > 0.0 && at_b[p] > 0.0)) continue;
      ++crossings;
      ASSERT_FALSE(engine.selfPairTableProvesApart(p, qa.data(), qb.data()))
          << links(b)[static_cast<std::size_t>(pairs[p].first)].name << " - "
          << links(b)[static_cast<std::size_t>(pairs[p].second)].name << ", through a contact";
    }
  }
  // Both answers occur often, and so do contacts between apart ends, or the test would mean little.
  EXPECT_GT(proofs, 300u);
  EXPECT_GT(refused, 10u);
  EXPECT_GE(crossings, 10u);
}

// The tables are made by the first self query (issue 15): threads that share a fresh engine
// and query it at once, each with its own workspace, get the verdicts one thread gets from an
// engine of its own. Run under ThreadSanitizer too (tools/run-tests --tsan).
TEST(SelfCollision, ThreadsSharingAFreshEngineAgreeWithOneThread) {
  const BothArms b;
  std::mt19937_64 rng(16);
  std::vector<Eigen::VectorXd> states;
  for (int n = 0; n < 200; ++n) states.push_back(test::randomConfiguration(b.arms, rng));
  std::vector<int> expected;
  {
    const DistanceEngine alone(b.model, b.arms, {}, b.exemptions);
    const auto ws = alone.makeWorkspace();
    for (const auto& q : states) expected.push_back(alone.selfCollision(q.data(), *ws) ? 1 : 0);
  }
  const DistanceEngine shared(b.model, b.arms, {}, b.exemptions);
  constexpr int kThreads = 4;
  std::vector<std::vector<int>> verdicts(kThreads);
  std::vector<std::thread> threads;
  std::atomic<int> waiting{kThreads};
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      const auto ws = shared.makeWorkspace();
      waiting.fetch_sub(1);
      while (waiting.load() > 0) {
      }  // all at once, so that the first queries meet
      for (std::size_t k = 0; k < states.size(); ++k) {
        // Each thread starts at its own state: the first queries differ too.
        const std::size_t i = (k + static_cast<std::size_t>(t) * 50) % states.size();
        verdicts[static_cast<std::size_t>(t)].push_back(static_cast<int>(i) * 2 + (shared.selfCollision(states[i].data(), *ws) ? 1 : 0));
      }
    });
  }
  for (auto& th : threads) th.join();
  int contacts = 0;
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(verdicts[static_cast<std::size_t>(t)].size(), states.size());
    for (const int v : verdicts[static_cast<std::size_t>(t)]) {
      ASSERT_EQ(v % 2, expected[static_cast<std::size_t>(v / 2)]) << "thread " << t << ", state " << v / 2;
      contacts += v % 2;
    }
  }
  EXPECT_GT(contacts, 0);
}

}  // namespace
}  // namespace safeplan
