// The scenario file: the shipped scenarios load, and every kind of bad input is one
// InputError naming the file, the line and the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

namespace fs = std::filesystem;

TEST(Scenario, BalloonsLoadsWithItsPeopleAndTheirGaze) {
  const Scenario s = loadScenario(test::sourcePath("scenarios/balloons.yaml"));
  EXPECT_EQ(s.scene.group->dof(), 7u);
  EXPECT_EQ(s.goal.kind, GoalSpec::Kind::Joints);
  ASSERT_EQ(s.humans.size(), 2u);
  EXPECT_FALSE(s.humans[0].timeline.has_value());
  ASSERT_TRUE(s.humans[1].timeline.has_value());
  EXPECT_DOUBLE_EQ(s.humans[1].timeline->endTime(), 8.0);
  EXPECT_EQ(s.allObstacles().size(), 10u + 2u * 10u);  // five balloons and their rods, ten parts each
  const auto viewers = s.viewers();
  ASSERT_EQ(viewers.size(), 2u);
  EXPECT_LT(viewers[0].gaze.x(), -0.9);  // alice faces the robot (-x), looking slightly down
  EXPECT_LT(viewers[0].gaze.z(), 0.0);
  EXPECT_DOUBLE_EQ(s.planner.alpha_clearance, 0.7);
  EXPECT_EQ(s.planner.threads, 2);
  // The five balloons are dynamic in the simulation, each held by its rod or string.
  ASSERT_EQ(s.simulation.balloons.size(), 5u);
  EXPECT_EQ(s.scene.obstacles[s.simulation.balloons[0].balloon].name, "balloon_near");
  EXPECT_EQ(s.scene.obstacles[s.simulation.balloons[0].rod].name, "rod_near");
  EXPECT_EQ(s.scene.obstacles[s.simulation.balloons[1].balloon].name, "balloon_far");
  EXPECT_DOUBLE_EQ(s.simulation.balloons[1].mass, 0.02);
}

TEST(Scenario, OneDistanceEngineMatchesItsObstaclesUntilEditedAndRebuilt) {
  Scenario s = loadScenario(test::sourcePath("scenarios/balloons.yaml"));
  ASSERT_TRUE(s.engine);
  EXPECT_EQ(checkedEngine(s).get(), s.engine.get());
  EXPECT_EQ(s.engine->obstacles().size(), s.allObstacles().size());
  s.scene.obstacles[0].root_T_obstacle.translation().x() += 0.1;  // edited by hand
  EXPECT_THROW(checkedEngine(s), std::logic_error);
  rebuildEngine(s);
  EXPECT_EQ(checkedEngine(s)->obstacles()[0].root_T_obstacle.translation().x(),
            s.scene.obstacles[0].root_T_obstacle.translation().x());
}

TEST(Scenario, TheSphereToleranceIsTheEnginesAndCanBeChanged) {
  Scenario s = loadScenario(test::sourcePath("scenarios/balloons.yaml"));
  EXPECT_DOUBLE_EQ(s.planner.sphere_tolerance, 0.01);
  EXPECT_DOUBLE_EQ(s.engine->sphereTolerance(), 0.01);
  const std::size_t coarse = s.engine->sphereCount();
  setSphereTolerance(s, 0.005);
  EXPECT_DOUBLE_EQ(checkedEngine(s)->sphereTolerance(), 0.005);
  EXPECT_GT(s.engine->sphereCount(), coarse);
  EXPECT_THROW(setSphereTolerance(s, 0.0005), SettingError);
  EXPECT_THROW(setSphereTolerance(s, 0.2), SettingError);
  EXPECT_DOUBLE_EQ(s.planner.sphere_tolerance, 0.005);  // a refused value changes nothing
  s.planner.sphere_tolerance = 0.02;  // edited by hand, the engine not rebuilt
  EXPECT_THROW(checkedEngine(s), std::logic_error);
}

TEST(Scenario, ExactBelowIsTheEnginesAndCanBeChanged) {
  Scenario s = loadScenario(test::sourcePath("scenarios/balloons.yaml"));
  EXPECT_EQ(s.planner.exact_below, 0.0);  // a written scenario: spheres only
  EXPECT_EQ(s.engine->options().exact_below, 0.0);
  setExactBelow(s, 0.01);
  EXPECT_DOUBLE_EQ(checkedEngine(s)->options().exact_below, 0.01);
  EXPECT_THROW(setExactBelow(s, -0.001), SettingError);
  EXPECT_THROW(setExactBelow(s, 0.06), SettingError);
  EXPECT_DOUBLE_EQ(s.planner.exact_below, 0.01);  // a refused value changes nothing
  s.planner.exact_below = 0.02;  // edited by hand, the engine not rebuilt
  EXPECT_THROW(checkedEngine(s), std::logic_error);
}

TEST(Scenario, PoseGoalsAreLeftToThePlanner) {
  // The IK of a pose goal is solved once, by plan() (tests/ompl/test_planning_roots.cpp).
  for (const char* name : {"scenarios/handover.yaml", "scenarios/cluttered.yaml"}) {
    const Scenario s = loadScenario(test::sourcePath(name));
    ASSERT_EQ(s.goal.kind, GoalSpec::Kind::Pose) << name;
    EXPECT_EQ(s.goal.joints.size(), 0) << name;
    EXPECT_EQ(s.goal_location.field, "goal.pose") << name;
    EXPECT_GT(s.goal_location.line, 0) << name;
  }
}

struct BadCase {
  const char* name;
  std::string body;  // appended after the robot entry
  const char* field;
  int line;
  const char* says;
};

// gtest prints a parameter with this (and not as a dump of its bytes).
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class ScenarioErrors : public ::testing::TestWithParam<BadCase> {};

const char* kStart = "start: {right_s0: 0.0, right_s1: -0.55, right_e0: 0.0, right_e1: 0.75, right_w0: 0.0, right_w1: 1.26, right_w2: 0.0}\n";
const char* kGoal = "goal: {joints: {right_s0: 0.3, right_s1: -0.55, right_e0: 0.0, right_e1: 0.75, right_w0: 0.0, right_w1: 1.26, right_w2: 0.0}}\n";

TEST_P(ScenarioErrors, NameFileLineAndField) {
  const BadCase& c = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("safeplan-scenario-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / (std::string(c.name) + ".yaml")).string();
  std::ofstream(path) << "robot: {urdf: " << test::baxterUrdf() << ", base: base, tips: [right_gripper]}\n" << c.body;
  try {
    loadScenario(path);
    ADD_FAILURE() << c.name << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path) << e.what();
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

const std::string kBoth = std::string(kStart) + kGoal;
// Behind the robot, clear of the start and goal: a balloon on a rod and a rod too short for it.
const std::string kBalloonObstacles =
    "obstacles:\n"
    "  - {name: ball, category: object, shape: sphere, radius: 0.1, position: [-1.5, 0.0, 0.1]}\n"
    "  - {name: rod, category: object, shape: cylinder, radius: 0.005, length: 0.92, position: [-1.5, 0.0, -0.46]}\n"
    "  - {name: low, category: object, shape: cylinder, radius: 0.005, length: 0.5, position: [-1.5, 0.0, -0.67]}\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, ScenarioErrors,
    ::testing::Values(
        BadCase{"unknown_key", "start: {}\nplaner: {}\n", "planer", 3, "unknown key"},
        BadCase{"missing_start", kGoal, "start", 1, "missing required field"},
        BadCase{"incomplete_start", "start: {right_s0: 0.0}\n", "start", 2, "missing the group joint 'right_s1'"},
        BadCase{"start_out_of_limits",
                "start: {right_s0: 0.0, right_s1: -0.55, right_e0: 0.0, right_e1: 2.9, right_w0: 0.0, right_w1: 1.26, "
                "right_w2: 0.0}\n",
                "start.right_e1", 2, "outside the joint limits"},
        BadCase{"unknown_joint", "start: {right_s7: 0.0}\n", "start.right_s7", 2, "unknown joint"},
        BadCase{"start_in_collision",
                "start: {right_s0: 0.0, right_s1: -0.55, right_e0: 0.0, right_e1: 0.75, right_w0: 0.0, right_w1: 1.26, "
                "right_w2: 0.0}\nobstacles:\n  - {name: block, category: object, shape: sphere, radius: 0.1, position: "
                "[0.636, -0.831, 0.195]}\ngoal: {joints: {}}\n",
                "start", 2, "in collision with 'block'"},
        BadCase{"goal_both", (kStart + std::string("goal: {joints: {}, pose: {position: [0.6, -0.8, 0.2]}}\n")), "goal", 3,
                "exactly one"},
        BadCase{"goal_in_collision",
                (kBoth + "obstacles:\n  - {name: ball, category: object, shape: sphere, radius: 0.05, position: "
                         "[0.78, -0.636, 0.195]}\n")
                    ,
                "goal.joints", 3, "not free"},
        BadCase{"alpha_sum", (kBoth + "planner: {alpha: [0.7, 0.4]}\n"), "planner.alpha", 4, "add up to 1"},
        BadCase{"threads_type", (kBoth + "planner: {threads: many}\n"), "planner.threads", 4, "whole number"},
        BadCase{"time_unbounded", (kBoth + "planner: {time: 1e300}\n"), "planner.time", 4,
                "expected a planning time above 0 s and at most 1e+06 s"},
        BadCase{"sphere_tolerance", (kBoth + "planner: {sphere_tolerance: 0}\n"), "planner.sphere_tolerance", 4,
                "from 0.001 to 0.05 m"},
        BadCase{"exact_below", (kBoth + "planner: {exact_below: -0.01}\n"), "planner.exact_below", 4,
                "from 0 (spheres only) to 0.05 m"},
        BadCase{"range_zero", (kBoth + "planner: {range: 0}\n"), "planner.range", 4, "of at least 0.001"},
        BadCase{"range_infinite", (kBoth + "planner: {range: .inf}\n"), "planner.range", 4, "expected a finite number"},
        BadCase{"human_height", (kBoth + "humans:\n  - {name: eve, height: 3.0, feet: [1.5, 0.0]}\n"),
                "humans[0]", 5, "height"},
        BadCase{"human_unknown_key", (kBoth + "humans:\n  - {name: eve, hat: red}\n"), "humans[0].hat", 5,
                "unknown key"},
        BadCase{"timeline_unsorted",
                (kBoth + "humans:\n  - name: eve\n    feet: [1.5, 0.0]\n    timeline:\n      - {time: 2.0}\n      - "
                         "{time: 1.0}\n")
                    ,
                "humans[0]", 5, "increasing"},
        BadCase{"duplicate_human",
                (kBoth + "humans:\n  - {name: eve, feet: [1.5, 0.0]}\n  - {name: eve, feet: [1.5, 1.0]}\n"),
                "humans[1].name", 6, "duplicate"},
        BadCase{"camera_fov", (kBoth + "simulation: {camera: {fov: 4.0}}\n"), "simulation.camera.fov", 4,
                "below pi"},
        BadCase{"balloon_not_sphere", (kBoth + kBalloonObstacles + "simulation: {balloons: [{balloon: rod, rod: rod}]}\n"),
                "simulation.balloons[0].balloon", 8, "not a sphere"},
        BadCase{"balloon_unknown", (kBoth + kBalloonObstacles + "simulation: {balloons: [{balloon: ball, rod: stick}]}\n"),
                "simulation.balloons[0].rod", 8, "no obstacle named 'stick'"},
        BadCase{"balloon_twice",
                (kBoth + kBalloonObstacles +
                 "simulation:\n  balloons:\n    - {balloon: ball, rod: rod}\n    - {balloon: ball, rod: rod}\n"),
                "simulation.balloons[1].balloon", 11, "already part of a balloon"},
        BadCase{"balloon_mass", (kBoth + kBalloonObstacles + "simulation: {balloons: [{balloon: ball, rod: rod, mass: 0}]}\n"),
                "simulation.balloons[0].mass", 8, "positive value in kg"},
        BadCase{"balloon_rod_short",
                (kBoth + kBalloonObstacles + "simulation: {balloons: [{balloon: ball, rod: low}]}\n"),
                "simulation.balloons[0].rod", 8, "neither end of the rod reaches the balloon"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

// A balloon hung from the ceiling: its rod (a string) is above it, and the string's upper end
// is the anchor the simulation hinges it at.
TEST(Scenario, AHungBalloonIsHeldByTheStringAbove) {
  const fs::path dir = fs::temp_directory_path() / ("safeplan-hung-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "hung.yaml").string();
  std::ofstream(path) << "robot: {urdf: " << test::baxterUrdf() << ", base: base, tips: [right_gripper]}\n"
                      << kBoth
                      << "obstacles:\n"
                         "  - {name: ball, category: object, shape: sphere, radius: 0.1, position: [-1.5, 0.0, 1.0]}\n"
                         "  - {name: string, category: object, shape: cylinder, radius: 0.005, length: 0.5, "
                         "position: [-1.5, 0.0, 1.35]}\n"
                         "simulation: {balloons: [{balloon: ball, rod: string}]}\n";
  const Scenario s = loadScenario(path);
  fs::remove_all(dir);
  ASSERT_EQ(s.simulation.balloons.size(), 1u);
  const RodEnds ends = rodEnds(s.scene.obstacles[s.simulation.balloons[0].rod], s.scene.obstacles[s.simulation.balloons[0].balloon]);
  EXPECT_NEAR(ends.root_p_holder.z(), 1.1, 1e-12);  // at the balloon's top
  EXPECT_NEAR(ends.root_p_anchor.z(), 1.6, 1e-12);  // on the ceiling
  EXPECT_NEAR(ends.root_p_anchor.x(), -1.5, 1e-12);
}

}  // namespace
}  // namespace safeplan
