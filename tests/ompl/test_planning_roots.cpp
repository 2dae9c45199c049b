// plan()'s roots: the start and the goal configurations are judged by the planner's own
// model (conservative sphere covers), not only by the exact model loadScenario() uses, and
// a pose goal's inverse kinematics is solved once, in goalConfigurations().
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <system_error>
#include <tuple>
#include <vector>

#include <unistd.h>

#include "safeplan/base/error.hpp"
#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/model/inverse_kinematics.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/ompl/planning.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "test_support.hpp"

namespace safeplan::test {
namespace {

namespace fs = std::filesystem;

std::string slurpFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

const char* kStart =
    "start: {right_s0: 0.187764, right_s1: -0.974003, right_e0: 0.799217, right_e1: 2.16558, right_w0: -2.17295, "
    "right_w1: 0.749765, right_w2: -1.38327}\n";
const char* kGoal =
    "goal:\n  joints: {right_s0: -0.482604, right_s1: 0.110577, right_e0: 2.32471, right_e1: 0.0406302, right_w0: "
    "-1.06678, right_w1: 0.868917, right_w2: 0.74015}\n";

// The folder of this test program's scenario files, removed when the program ends (each
// ctest process has its own).
const fs::path& scenarioFolder() {
  struct Folder {
    fs::path path;
    ~Folder() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Folder folder{fs::temp_directory_path() / ("safeplan-roots-" + std::to_string(::getpid()))};
  return folder.path;
}

// A scenario file with the balloons scenario's start and goal and one sphere obstacle.
std::string writeScenario(const std::string& name, const Eigen::Vector3d& centre, double radius) {
  const fs::path& dir = scenarioFolder();
  fs::create_directories(dir);
  const std::string path = (dir / (name + ".yaml")).string();
  std::ofstream(path) << "robot: {urdf: " << baxterUrdf() << ", base: base, tips: [right_gripper]}\n"
                      << kStart << kGoal << "obstacles:\n  - {name: ball, category: object, shape: sphere, radius: "
                      << radius << ", position: [" << centre.x() << ", " << centre.y() << ", " << centre.z() << "]}\n";
  return path;
}

struct NearBall {
  Eigen::Vector3d centre;
  double exact = 0.0;    // [m] exact distance to the robot at q
  double spheres = 0.0;  // [m] the sphere model's
};

// A ball of `radius` about 4 mm from the arm at q by the exact model, placed where the
// sphere model sees it in contact and the sphere model sees configuration `clear` at least
// 2 cm away: along rays from link origins, bisecting the distance.
std::optional<NearBall> ballWithinTolerance(const Scenario& sc, const Eigen::VectorXd& q, const Eigen::VectorXd& clear,
                                            double radius) {
  const RobotModel& robot = *sc.scene.robot;
  const JointGroup& group = *sc.scene.group;
  GroupKinematics fk(robot, group, sc.reference);
  fk.setConfiguration(q);
  auto measure = [&](const Eigen::Vector3d& c, const Eigen::VectorXd& at) {
    Obstacle o;
    o.name = "ball";
    o.shape = Shape::sphere(radius);
    o.root_T_obstacle = Eigen::Isometry3d::Identity();
    o.root_T_obstacle.translation() = c;
    DistanceEngineOptions options;
    options.reference = sc.reference;
    const DistanceEngine engine(robot, group, {o}, sc.scene.self_collision_exemptions, options);
    const auto ws = engine.makeWorkspace();
    DistanceReport exact, spheres;
    engine.obstacleDistances(at.data(), DistanceModel::Exact, *ws, exact);
    engine.obstacleDistances(at.data(), DistanceModel::Spheres, *ws, spheres);
    return std::make_pair(exact.min_distance, spheres.min_distance);
  };
  const DistanceEngine bare(robot, group, {}, sc.scene.self_collision_exemptions);
  for (const int link : bare.linkSlots()) {
    const Eigen::Vector3d origin = fk.rootTLink(link).translation();
    const std::array<Eigen::Vector3d, 5> directions = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1),
                                                       Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 1, 0),
                                                       Eigen::Vector3d(0, -1, 0)};
    for (const Eigen::Vector3d& dir : directions) {
      double lo = 0.0, hi = 0.6;  // along the ray: inside the link at lo, well clear at hi
      if (measure(origin + hi * dir, q).first < 0.05) continue;
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        (measure(origin + mid * dir, q).first < 0.004 ? lo : hi) = mid;
      }
      const Eigen::Vector3d c = origin + hi * dir;
      const auto [exact, spheres] = measure(c, q);
      if (exact > 0.0 && exact < 0.01 && spheres <= 0.0 && measure(c, clear).second > 0.02) {
        return NearBall{c, exact, spheres};
      }
    }
  }
  return std::nullopt;
}

// plan() on the scenario file must fail at once with one InputError at `field`.
void expectRefused(const std::string& path, const std::string& field, int line, const std::vector<std::string>& says) {
  const Scenario sc = loadScenario(path);  // free by the exact model: loads
  PlanRequest r;
  r.iterations = 50;
  r.threads = 1;
  try {
    plan(sc, r);
    ADD_FAILURE() << path << ": planned";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(e.field(), field);
    EXPECT_EQ(e.line(), line);
    const std::string what = e.what();
    for (const std::string& part : says) EXPECT_NE(what.find(part), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line";
  }
}

TEST(PlanRoots, StartWithinTheSphereToleranceIsBadInputNamingStartObstacleAndTolerance) {
  const Scenario base = loadScenario(writeScenario("plain", Eigen::Vector3d(-1.5, 0.0, 0.0), 0.03));
  const auto ball = ballWithinTolerance(base, base.start, base.goal.joints, 0.03);
  ASSERT_TRUE(ball.has_value()) << "no place found for the test's ball";
  expectRefused(writeScenario("start_near", ball->centre, 0.03), "start", 2,
                {"'ball'", "tolerance, 0.01 m", "exact distance is " + numberText(ball->exact)});
}

TEST(PlanRoots, GoalWithinTheSphereToleranceIsBadInputNamingGoal) {
  const Scenario base = loadScenario(writeScenario("plain", Eigen::Vector3d(-1.5, 0.0, 0.0), 0.03));
  const auto ball = ballWithinTolerance(base, base.goal.joints, base.start, 0.03);
  ASSERT_TRUE(ball.has_value()) << "no place found for the test's ball";
  expectRefused(writeScenario("goal_near", ball->centre, 0.03), "goal.joints", 4,
                {"'ball'", "tolerance, 0.01 m", "exact distance is " + numberText(ball->exact)});
}

TEST(PlanRoots, PoseGoalOutOfReachIsBadInputAtTheGoalPose) {
  const fs::path& dir = scenarioFolder();
  fs::create_directories(dir);
  const std::string path = (dir / "far_pose.yaml").string();
  std::ofstream(path) << "robot: {urdf: " << baxterUrdf() << ", base: base, tips: [right_gripper]}\n"
                      << kStart << "goal: {pose: {position: [2.5, -0.3, 0.3], rpy: [0, 0, 0]}}\n";
  expectRefused(path, "goal.pose", 3, {"no configuration of the group reaches"});
}

// The refusals are RootErrors that say which root, for callers that record it (a batch's
// "invalid start" / "invalid goal") without reading the message.
TEST(PlanRoots, RefusedRootsAreRootErrorsNamingTheRoot) {
  const Scenario base = loadScenario(writeScenario("plain", Eigen::Vector3d(-1.5, 0.0, 0.0), 0.03));
  const auto start_ball = ballWithinTolerance(base, base.start, base.goal.joints, 0.03);
  const auto goal_ball = ballWithinTolerance(base, base.goal.joints, base.start, 0.03);
  ASSERT_TRUE(start_ball && goal_ball) << "no place found for the test's balls";
  PlanRequest r;
  r.iterations = 50;
  r.threads = 1;
  for (const auto& [name, centre, root] : {std::make_tuple("start_near", start_ball->centre, RootError::Root::Start),
                                           std::make_tuple("goal_near", goal_ball->centre, RootError::Root::Goal)}) {
    const Scenario sc = loadScenario(writeScenario(name, centre, 0.03));
    try {
      plan(sc, r);
      ADD_FAILURE() << name << ": planned";
    } catch (const RootError& e) {
      EXPECT_EQ(e.root(), root) << name;
    }
  }
  const fs::path& dir = scenarioFolder();
  const std::string far = (dir / "far_pose_root.yaml").string();
  std::ofstream(far) << "robot: {urdf: " << baxterUrdf() << ", base: base, tips: [right_gripper]}\n"
                     << kStart << "goal: {pose: {position: [2.5, -0.3, 0.3], rpy: [0, 0, 0]}}\n";
  try {
    plan(loadScenario(far), r);
    ADD_FAILURE() << "planned to an unreachable pose";
  } catch (const RootError& e) {
    EXPECT_EQ(e.root(), RootError::Root::Goal);
    EXPECT_EQ(e.field(), "goal.pose");
  }
}

TEST(PlanRoots, PlanningSharesTheScenariosDistanceEngine) {
  const Scenario sc = loadScenario(sourcePath("scenarios/balloons.yaml"));
  PlanRequest r;
  r.iterations = 20;
  r.threads = 1;
  const PlanOutcome out = plan(sc, r);
  EXPECT_EQ(out.model->sharedEngine().get(), sc.engine.get()) << "plan() built a second engine";
}

// Moved from the scenario tests with the IK: every goal configuration of a pose goal
// reaches the pose and is free by the exact model too.
TEST(PlanRoots, PoseGoalsGetFreeConfigurationsThatReachThem) {
  for (const char* name : {"scenarios/handover.yaml", "scenarios/cluttered.yaml"}) {
    const Scenario s = loadScenario(sourcePath(name));
    ASSERT_EQ(s.goal.kind, GoalSpec::Kind::Pose) << name;
    const auto goals = goalConfigurations(s, *makeSafetyModel(s, 0.7), 8, s.planner.seed);
    ASSERT_FALSE(goals.empty()) << name;
    GroupKinematics fk(*s.scene.robot, *s.scene.group, s.reference);
    DistanceEngineOptions options;
    options.reference = s.reference;
    const DistanceEngine engine(*s.scene.robot, *s.scene.group, s.allObstacles(), s.scene.self_collision_exemptions,
                                options);
    for (const Eigen::VectorXd& g : goals) {
      const auto [position, angle] = poseError(s.goal.pose, g.data(), fk);
      EXPECT_LE(position, s.goal.pose.position_tolerance) << name;
      EXPECT_LE(angle, s.goal.pose.orientation_tolerance) << name;
      DistanceReport r;
      engine.evaluate(g.data(), DistanceModel::Exact, *engine.makeWorkspace(), r);
      EXPECT_FALSE(r.in_collision) << name;
      EXPECT_FALSE(r.self_collision) << name;
    }
  }
}

// Both arms with a pose goal for one gripper (the other has none): every goal configuration
// reaches the pose with the right arm and leaves the left arm where it starts. Without
// IkOptions::hold the random restarts of the IK sent the left arm anywhere.
TEST(PlanRoots, BothArmsPoseGoalOfOneGripperKeepsTheOtherArmAtItsStart) {
  const fs::path& dir = scenarioFolder();
  fs::create_directories(dir);
  const std::string path = (dir / "both_arms_pose.yaml").string();
  {
    std::string text = slurpFile(sourcePath("scenarios/both_arms.yaml"));
    const std::size_t goal = text.find("\ngoal:"), end = text.find("\nobstacles:");
    ASSERT_TRUE(goal != std::string::npos && end != std::string::npos);
    text = text.substr(0, goal + 1) +
           "goal: {pose: {link: right_gripper, position: [0.45, -1.0, 0.45], rpy: [0, 0, 0], orientation_tolerance: 3.2, "
           "position_tolerance: 0.02}}\n" +
           text.substr(end + 1);
    const std::string relative = "urdf: robots/";
    text.replace(text.find(relative), relative.size(), "urdf: " + sourcePath("scenarios/robots/"));
    std::ofstream(path) << text;
  }
  const Scenario s = loadScenario(path);
  ASSERT_EQ(s.scene.group->dof(), 14u);
  const auto goals = goalConfigurations(s, *makeSafetyModel(s, 0.7), 8, s.planner.seed);
  ASSERT_GE(goals.size(), 2u) << "want several IK solutions, restarts among them";
  GroupKinematics fk(*s.scene.robot, *s.scene.group, s.reference);
  for (const Eigen::VectorXd& g : goals) {
    EXPECT_LE(poseError(s.goal.pose, g.data(), fk).first, s.goal.pose.position_tolerance);
    EXPECT_EQ(g.tail(7), s.start.tail(7)) << "the left arm moved";
    EXPECT_GT((g.head(7) - s.start.head(7)).norm(), 0.1);
  }
  PlanRequest r;
  r.iterations = 150;
  r.threads = 1;
  const PlanOutcome out = plan(s, r);
  ASSERT_TRUE(out.solved);
  EXPECT_EQ(out.path.back().tail(7), s.start.tail(7));
}

}  // namespace
}  // namespace safeplan::test
