// `safeplan import` (issue 12): MoveIt planning scenes (YAML and the text .scene format) and
// motion-plan requests as scenarios; poses composed through the object's pose and frame, the
// cylinder's [height, radius], strict errors that write nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <Eigen/Geometry>

#include "cli_support.hpp"
#include "input_support.hpp"
#include "safeplan/scenario/moveit_import.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

namespace fs = std::filesystem;
using test::expectInputError;
using test::TempDir;

// The right arm's start and goal of balloons.yaml (free in the project's Baxter).
const char* kRequest = R"(start_state:
  joint_state:
    name: [right_s0, right_s1, right_e0, right_e1, right_w0, right_w1, right_w2]
    position: [0.187764, -0.974003, 0.799217, 2.16558, -2.17295, 0.749765, -1.38327]
group_name: right_arm
goal_constraints:
  - joint_constraints:
      - {joint_name: right_s0, position: -0.482604}
      - {joint_name: right_s1, position: 0.110577}
      - {joint_name: right_e0, position: 2.32471}
      - {joint_name: right_e1, position: 0.0406302}
      - {joint_name: right_w0, position: -1.06678}
      - {joint_name: right_w1, position: 0.868917}
      - {joint_name: right_w2, position: 0.74015}
)";

// Three objects: a box under an object pose, a cylinder [height, radius], and a sphere in
// the torso's frame (fixed to the root at identity).
const char* kScene = R"(name: shelf
robot_state:
  joint_state: {name: [head_pan], position: [0.0]}
  multi_dof_joint_state: {joint_names: [virtual_joint], transforms: [{translation: [0, 0, 0], rotation: [0, 0, 0, 1]}]}
world:
  collision_objects:
    - id: table
      pose: {position: [1.2, 0.0, -0.3], orientation: [0, 0, 0.7071067811865476, 0.7071067811865476]}
      primitives: [{type: box, dimensions: [0.6, 0.4, 0.05]}]
      primitive_poses: [{position: [0.1, 0, 0], orientation: [0, 0, 0, 1]}]
    - id: can
      primitives: [{type: cylinder, dimensions: [0.14, 0.03]}]
      primitive_poses: [{position: [1.1, 0.3, 0.38], orientation: [0, 0, 0, 1]}]
    - id: ball
      header: {frame_id: torso}
      primitives: [{type: sphere, dimensions: [0.05]}]
      primitive_poses: [{position: [1.0, 0.6, 0.5], orientation: [0, 0, 0, 1]}]
)";

// The same objects in MoveIt's text format (the newer form for the table: its pose first).
const char* kTextScene = R"(shelf
* table
1.2 0 -0.3
0 0 0.7071067811865476 0.7071067811865476
1
box
0.6 0.4 0.05
0.1 0 0
0 0 0 1
0.5 0.5 0.5 1
* can
1
cylinder
0.14 0.03
1.1 0.3 0.38
0 0 0 1
0 0 1 1
* ball
1
sphere
0.05
1.0 0.6 0.5
0 0 0 1
1 0 0 1
.
)";

const RobotModel& baxter() {
  static const RobotModel model = RobotModel::fromUrdfFile(test::baxterUrdf());
  return model;
}

void expectTheThreeObjects(const MoveItProblem& p) {
  ASSERT_EQ(p.obstacles.size(), 3u);
  const Obstacle& table = p.obstacles[0];
  EXPECT_EQ(table.name, "table");
  EXPECT_EQ(table.shape.type, ShapeType::Box);
  // The object's pose turns the primitive's offset (0.1, 0, 0) by 90 degrees about z.
  EXPECT_LT((table.root_T_obstacle.translation() - Eigen::Vector3d(1.2, 0.1, -0.3)).norm(), 1e-12);
  const Obstacle& can = p.obstacles[1];
  EXPECT_EQ(can.shape.type, ShapeType::Cylinder);
  EXPECT_DOUBLE_EQ(can.shape.length, 0.14);
  EXPECT_DOUBLE_EQ(can.shape.radius, 0.03);
  EXPECT_EQ(p.obstacles[2].shape.type, ShapeType::Sphere);
  EXPECT_LT((p.obstacles[2].root_T_obstacle.translation() - Eigen::Vector3d(1.0, 0.6, 0.5)).norm(), 1e-12);
}

TEST(MoveItImport, YamlAndTextScenesGiveTheSameObstaclesAndTheRequestItsStartAndGoal) {
  TempDir dir;
  const MoveItProblem from_yaml = readMoveItScene(dir.write("shelf.yaml", kScene), baxter());
  const MoveItProblem from_text = readMoveItScene(dir.write("shelf.scene", kTextScene), baxter());
  expectTheThreeObjects(from_yaml);
  expectTheThreeObjects(from_text);
  EXPECT_EQ(from_text.scene_name, "shelf");
  MoveItProblem p = from_yaml;
  readMoveItRequest(dir.write("request.yaml", kRequest), baxter(), p);
  EXPECT_EQ(p.group, "right_arm");
  EXPECT_EQ(p.goal.size(), 7u);
  EXPECT_DOUBLE_EQ(p.state.at("right_e1"), 2.16558);
  EXPECT_EQ(baxterGroupTips("both_arms"), (std::vector<std::string>{"right_gripper", "left_gripper"}));
  // As a scenario: it loads, with the start and goal of the request.
  const std::string text = scenarioYaml(p, baxter(), fs::relative(test::baxterUrdf(), dir.path()).string(), "base",
                                        baxterGroupTips(p.group));
  const Scenario sc = parseScenario(text, (dir.path() / "imported.yaml").string());
  EXPECT_EQ(sc.scene.obstacles.size(), 3u);
  EXPECT_NEAR(sc.goal.joints[3], 0.0406302, 1e-15);
  // A grasp's fingers keep 1-2 cm from the object: contact is decided by the exact model.
  EXPECT_EQ(sc.planner.exact_below, kImportedExactBelow);
  EXPECT_EQ(sc.engine->options().exact_below, kImportedExactBelow);
}

TEST(MoveItImport, BadScenesAndRequestsNameTheFileAndTheField) {
  TempDir dir;
  std::string unknown_frame = kScene;
  unknown_frame.replace(unknown_frame.find("frame_id: torso"), 15, "frame_id: world");
  InputError e = expectInputError([&] { readMoveItScene(dir.write("frame.yaml", unknown_frame), baxter()); });
  EXPECT_NE(std::string(e.what()).find("frame 'world'"), std::string::npos) << e.what();
  EXPECT_GT(e.line(), 0);

  std::string cone = kScene;
  cone.replace(cone.find("type: sphere"), 12, "type: cone");
  e = expectInputError([&] { readMoveItScene(dir.write("cone.yaml", cone), baxter()); });
  EXPECT_NE(std::string(e.what()).find("'cone' is not supported"), std::string::npos) << e.what();

  std::string joint = kRequest;
  joint.replace(joint.find("{joint_name: right_w2"), 21, "{joint_name: r_gripper_l_finger_joint");
  MoveItProblem p;
  e = expectInputError([&] { readMoveItRequest(dir.write("joint.yaml", joint), baxter(), p); });
  EXPECT_NE(std::string(e.what()).find("joint 'r_gripper_l_finger_joint' is not a movable joint"), std::string::npos)
      << e.what();
  EXPECT_NE(std::string(e.what()).find("goal_constraints"), std::string::npos) << e.what();

  std::string text = kTextScene;
  text.erase(text.rfind(".\n"));
  e = expectInputError([&] { readMoveItScene(dir.write("open.scene", text), baxter()); });
  EXPECT_NE(std::string(e.what()).find("without '.'"), std::string::npos) << e.what();

  // Found by fuzz_moveit: goal_constraints as a map (a list item's "- " mangled into a key)
  // was indexed as a list, and yaml-cpp's invalid node threw YAML::InvalidNode.
  std::string mapped = kRequest;
  mapped.replace(mapped.find("  - joint_constraints:"), 22, "  -x_joint_constraints:");
  e = expectInputError([&] { readMoveItRequest(dir.write("mapped.yaml", mapped), baxter(), p); });
  EXPECT_EQ(e.field(), "goal_constraints") << e.what();
  EXPECT_NE(std::string(e.what()).find("expected a list, found a map"), std::string::npos) << e.what();

  // Found by fuzz_moveit: a shape count of 7.8e9 overflowed its conversion to int
  // (UndefinedBehaviorSanitizer); now a count the rest of the file cannot hold is one error.
  std::string many = kTextScene;
  many.replace(many.find("* can\n1\n"), 8, "* can\n7811870000\n");
  e = expectInputError([&] { readMoveItScene(dir.write("many.scene", many), baxter()); });
  EXPECT_NE(std::string(e.what()).find("object 'can' has 7.81187e+09 shapes, more than the rest of the file holds"),
            std::string::npos)
      << e.what();
  EXPECT_EQ(e.line(), 12) << e.what();  // the count's line
}

TEST(MoveItImport, TheCommandWritesALoadableScenarioOrNothing) {
  TempDir dir;
  const std::string scene = dir.write("shelf.yaml", kScene), request = dir.write("request.yaml", kRequest);
  const std::string out = (dir.path() / "out" / "problem.yaml").string();
  fs::create_directories(dir.path() / "out");
  const auto ok = test::run("import " + scene + " --request " + request + " --robot " + test::baxterUrdf() + " --out " + out);
  ASSERT_EQ(ok.status, 0) << ok.err;
  const auto plan = test::run("plan " + out + " --iterations 50 --threads 1 --out " + (dir.path() / "PLAN.json").string());
  EXPECT_TRUE(plan.status == 0 || plan.status == 3) << plan.err;  // solved or not: a plan was made

  // A goal in self-collision (MotionBenchMaker's bookshelf request 1 for the left arm: its
  // upper elbow in the torso box): exit 2, nothing written.
  const std::string folded = std::string(kRequest).substr(0, std::string(kRequest).find("group_name:")) +
                             R"(group_name: left_arm
goal_constraints:
  - joint_constraints:
      - {joint_name: left_s0, position: -1.453073767345553}
      - {joint_name: left_s1, position: -0.6233331659660251}
      - {joint_name: left_e0, position: -0.2927312211601971}
      - {joint_name: left_e1, position: 0.9936035605408524}
      - {joint_name: left_w0, position: -1.077700296979432}
      - {joint_name: left_w1, position: -0.9765125196487413}
      - {joint_name: left_w2, position: 1.148537390820477}
)";
  const std::string bad_out = (dir.path() / "out" / "bad.yaml").string();
  test::expectBadInput("import " + scene + " --request " + dir.write("folded.yaml", folded) + " --robot " +
                           test::baxterUrdf() + " --out " + bad_out,
                       "folded.yaml", "nothing written");
  EXPECT_FALSE(fs::exists(bad_out));
}

}  // namespace
}  // namespace safeplan
