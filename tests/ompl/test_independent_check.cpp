// The planner's paths checked by code that shares nothing with it (issue 13): the kinematics
// and closed-form distances of support/independent_check.hpp, against every sphere and
// capsule of shipped scenarios (their balloons, their people's heads, limbs and torsos). The
// dense FCL check of planner_support.hpp stays; this one does not trust RobotModel, the
// distance engine or FCL. First the check itself is checked against the exact engine.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "independent_check.hpp"
#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/ompl/planning.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

namespace ind = test::independent;

// The scenario's spheres and capsules as the check measures them (root frame).
std::vector<ind::Round> roundsOf(const std::vector<Obstacle>& obstacles) {
  std::vector<ind::Round> rounds;
  for (const Obstacle& o : obstacles) {
    const Eigen::Vector3d half(0.0, 0.0, o.shape.length / 2.0);
    if (o.shape.type == ShapeType::Sphere) {
      rounds.push_back({o.name, o.root_T_obstacle.translation(), o.root_T_obstacle.translation(), o.shape.radius});
    } else if (o.shape.type == ShapeType::Capsule) {
      rounds.push_back({o.name, o.root_T_obstacle * -half, o.root_T_obstacle * half, o.shape.radius});
    }
  }
  return rounds;
}

ind::Arm armOf(const Scenario& scenario) {
  std::map<std::string, double> fixed;
  const auto& joints = scenario.scene.robot->joints();
  for (std::size_t j = 0; j < joints.size(); ++j) fixed[joints[j].name] = scenario.reference[static_cast<Eigen::Index>(j)];
  return ind::Arm(test::baxterUrdf(), scenario.scene.group->jointNames(), fixed);
}

// The closed forms and the engine's exact model (FCL) agree on random configurations and
// random spheres and capsules, to FCL's accuracy, pair by pair: the check measures the same
// solids at the same poses.
TEST(IndependentCheck, AgreesWithTheExactEngineOnRandomSpheresAndCapsules) {
  const Scenario scenario = loadScenario(test::sourcePath("scenarios/crossing.yaml"));
  const RobotModel& model = *scenario.scene.robot;
  const JointGroup& group = *scenario.scene.group;
  const ind::Arm arm = armOf(scenario);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Obstacle> obstacles;
  for (int i = 0; i < 24; ++i) {
    Obstacle o;
    o.name = "o" + std::to_string(i);
    const double radius = 0.02 + 0.08 * (u(rng) + 1.0) / 2.0;
    o.shape = i % 2 == 0 ? Shape::sphere(radius) : Shape::capsule(radius, 0.1 + 0.2 * (u(rng) + 1.0) / 2.0);
    o.root_T_obstacle = Eigen::Isometry3d::Identity();
    o.root_T_obstacle.translation() = Eigen::Vector3d(0.6 + 0.5 * u(rng), -0.5 + 0.6 * u(rng), 0.2 + 0.5 * u(rng));
    o.root_T_obstacle.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    obstacles.push_back(o);
  }
  DistanceEngineOptions options;
  options.reference = scenario.reference;
  const DistanceEngine engine(model, group, obstacles, {}, options);
  auto ws = engine.makeWorkspace();
  DistanceReport report;
  const std::vector<ind::Round> rounds = roundsOf(obstacles);
  double worst = 0.0;
  int compared = 0, contacts = 0;
  for (int k = 0; k < 300; ++k) {  // 0.2 s under ASan: not scaled
    const Eigen::VectorXd q = test::randomConfiguration(group, rng);
    engine.evaluate(q.data(), DistanceModel::Exact, *ws, report);
    const std::vector<Eigen::Isometry3d> poses = arm.solidPoses(q);
    for (std::size_t o = 0; o < rounds.size(); ++o) {
      double engine_min = std::numeric_limits<double>::infinity(), check_min = engine_min;
      for (std::size_t l = 0; l < engine.linkSlots().size(); ++l) engine_min = std::min(engine_min, report.distance(l, o));
      for (std::size_t s = 0; s < poses.size(); ++s) {
        const ind::Round& r = rounds[o];
        check_min = std::min(check_min, o % 2 == 0 ? ind::sphereToSolid(arm.solids()[s], poses[s], r.a, r.radius)
                                                   : ind::capsuleToSolid(arm.solids()[s], poses[s], r.a, r.b, r.radius));
      }
      // Both agree on contact; apart, on the distance (measured: within 2e-9 m).
      EXPECT_EQ(engine_min <= 0.0, check_min <= 0.0) << "configuration " << k << ", " << obstacles[o].name << ": engine "
                                                     << engine_min << ", check " << check_min;
      if (engine_min > 0.0 && check_min > 0.0) {
        worst = std::max(worst, std::abs(engine_min - check_min));
        ++compared;
      } else {
        ++contacts;
      }
    }
  }
  EXPECT_LT(worst, 1e-6) << "the largest difference [m] over " << compared << " pairs apart";
  EXPECT_GT(contacts, 10) << "the contact cases are what matters most";
  EXPECT_GT(compared, 1000);
  RecordProperty("largest_difference_m", std::to_string(worst));
  std::printf("%d pairs apart: largest difference %.3g m; %d in contact in both\n", compared, worst, contacts);
}

// Planned paths keep clear of every sphere and capsule, with the planner's features on and
// off and an OMPL baseline: the shipped scenarios with balloons and people, both arms too.
// First solutions: BiRRT*'s paths before any rewiring, and RRTConnect's.
TEST(IndependentCheck, PlannedPathsTouchNoSphereNorCapsule) {
  struct Case {
    const char* scenario;
    const char* planner;
    const char* disable;
  };
  for (const Case& c : {Case{"scenarios/balloons.yaml", "birrtstar", ""}, Case{"scenarios/balloons.yaml", "rrtconnect", ""},
                        Case{"scenarios/crossing.yaml", "birrtstar", ""}, Case{"scenarios/crossing.yaml", "birrtstar", "all"},
                        Case{"scenarios/both_arms.yaml", "birrtstar", ""}, Case{"scenarios/handover.yaml", "birrtstar", ""}}) {
    SCOPED_TRACE(std::string(c.scenario) + " " + c.planner + " disable=" + c.disable);
    const Scenario scenario = loadScenario(test::sourcePath(c.scenario));
    PlanRequest request;
    request.planner = c.planner;
    // The first solution (BiRRT*: a target clearance of 0 m is met by any path; RRTConnect
    // stops there anyway), found in the same iterations whatever the machine's speed (one
    // thread, a seed); the time is only a cap.
    request.time = 120.0;
    if (std::string(c.planner) == "birrtstar") request.target_clearance = 0.0;
    request.threads = 1;
    request.seed = 7;
    if (std::string(c.disable) == "all") request.disabled = {"all"};
    const PlanOutcome outcome = plan(scenario, request);
    ASSERT_TRUE(outcome.solved);
    const std::vector<ind::Round> rounds = roundsOf(scenario.allObstacles());
    ASSERT_FALSE(rounds.empty());
    // Every 1 mm of the arm's travel; under the sanitizers every 5 mm (the Release run checks
    // the same paths at 1 mm).
    const ind::Verdict v = ind::checkPath(armOf(scenario), outcome.path, rounds, test::kSanitizerBuild ? 5e-3 : 1e-3);
    EXPECT_GT(v.states, outcome.path.size());
    std::printf("%s %s%s%s: %zu states, nearest sphere or capsule %.4f m (%s, %s)\n", c.scenario, c.planner,
                *c.disable ? " --disable " : "", c.disable, v.states, v.min_distance, v.link.c_str(), v.obstacle.c_str());
    EXPECT_GT(v.min_distance, 0.0) << v.link << " touches " << v.obstacle << " (" << v.min_distance << " m) over "
                                   << v.states << " states";
    RecordProperty(std::string(c.scenario) + "/" + c.planner + "/min_distance_m", std::to_string(v.min_distance));
  }
}

// The check finds what is there: a sphere placed on a link's cylinder at a configuration of
// the path is a contact, and one 1 cm beside its surface is 1 cm away.
TEST(IndependentCheck, FindsAContactWhereOneIs) {
  const Scenario scenario = loadScenario(test::sourcePath("scenarios/crossing.yaml"));
  const ind::Arm arm = armOf(scenario);
  const Eigen::VectorXd q = scenario.start;
  const std::vector<Eigen::Isometry3d> poses = arm.solidPoses(q);
  std::size_t checked = 0;
  for (std::size_t s = 0; s < poses.size(); ++s) {
    const ind::Solid& solid = arm.solids()[s];
    if (solid.kind != ind::Solid::Kind::Cylinder) continue;
    const Eigen::Vector3d on_axis = poses[s].translation();
    const Eigen::Vector3d beside = poses[s] * Eigen::Vector3d(solid.radius + 0.01 + 0.005, 0.0, 0.0);
    const ind::Verdict inside = ind::checkPath(arm, {q}, {{"in", on_axis, on_axis, 0.005}});
    const ind::Verdict near = ind::checkPath(arm, {q}, {{"near", beside, beside, 0.005}});
    EXPECT_LT(inside.min_distance, 0.0) << solid.link;
    EXPECT_LE(near.min_distance, 0.01 + 1e-12) << solid.link;  // another solid may be nearer
    EXPECT_NEAR(ind::sphereToSolid(solid, poses[s], beside, 0.005), 0.01, 1e-12) << solid.link;
    ++checked;
  }
  EXPECT_GE(checked, 10u);
}

}  // namespace
}  // namespace safeplan
