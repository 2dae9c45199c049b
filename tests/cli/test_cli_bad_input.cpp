// Bad input through the tool (issue 12): a URDF's bad collision mesh through every command
// that loads a robot (fk, plan through a scenario, import), and bad MoveIt scenes and requests
// through import. Each case: exit status 2, nothing on stdout, exactly one line on stderr (no
// control bytes in it) naming the file and its line or field, and nothing written: no output
// file made, an existing one left as it was, nothing else left beside it.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "input_support.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/scenario/moveit_import.hpp"
#include "stl_support.hpp"

namespace safeplan {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using test::TempDir;

// A two-link robot: a box base, an arm whose collision is the mesh MESH, a gripper tip.
const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="mini">
  <link name="base">
    <collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
  </link>
  <link name="right_upper">
    <collision><origin xyz="0.3 0 0"/><geometry><mesh filename="MESH"/></geometry></collision>
  </link>
  <link name="right_gripper"/>
  <joint name="right_s0" type="revolute">
    <origin xyz="0 0 0.3"/>
    <parent link="base"/><child link="right_upper"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" velocity="1" effort="1"/>
  </joint>
  <joint name="right_hand" type="fixed">
    <origin xyz="0.6 0 0"/>
    <parent link="right_upper"/><child link="right_gripper"/>
  </joint>
</robot>
)";

const char* kScenario = R"(robot: {urdf: robot.urdf, base: base, tips: [right_gripper]}
start: {right_s0: -0.5}
goal: {joints: {right_s0: 0.5}}
obstacles:
  - {name: ball, category: object, shape: sphere, radius: 0.05, position: [1.2, 0, 0.3]}
)";

// A box in the root's frame and a ball in the gripper's, at the scene's robot state.
const char* kScene = R"(name: mini
robot_state:
  joint_state: {name: [right_s0], position: [0.0]}
world:
  collision_objects:
    - id: crate
      header: {frame_id: base}
      pose: {position: [1.5, 0.0, 0.0], orientation: [0, 0, 0, 1]}
      primitives: [{type: box, dimensions: [0.2, 0.2, 0.2]}]
      primitive_poses: [{position: [0, 0, 0.1], orientation: [0, 0, 0, 1]}]
    - id: ball
      header: {frame_id: right_gripper}
      primitives: [{type: sphere, dimensions: [0.05]}]
      primitive_poses: [{position: [0.5, 0, 0], orientation: [0, 0, 0, 1]}]
)";

const char* kRequest = R"(start_state:
  joint_state: {name: [right_s0], position: [-0.5]}
group_name: right_arm
goal_constraints:
  - joint_constraints:
      - {joint_name: right_s0, position: 0.5}
)";

const char* kTextScene = R"(mini
* crate
1.5 0 0
0 0 0 1
1
box
0.2 0.2 0.2
0 0 0.1
0 0 0 1
0.5 0.5 0.5 1
.
)";

std::string replaced(std::string text, const std::string& what, const std::string& by) {
  const std::size_t at = text.find(what);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << what << "' is not in the text";
    return text;
  }
  return text.replace(at, what.size(), by);
}

// The 1-based line of `text` on which `what` first appears.
int lineOf(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

// Every file in `dir` (recursively) with its contents.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = test::slurp(e.path());
  }
  return out;
}

// `safeplan ARGS`: exit 2, nothing on stdout, one printable line on stderr that holds each of
// `names`. Returns that line.
std::string expectOneLineError(const std::string& args, const std::vector<std::string>& names) {
  const test::RunResult r = test::run(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_EQ(r.out, "") << args;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n') << r.err;
  const bool printable = std::all_of(r.err.begin(), r.err.end() - (r.err.empty() ? 0 : 1), [](char c) {
    return static_cast<unsigned char>(c) >= 0x20 && c != 0x7f;
  });
  EXPECT_TRUE(printable) << "control bytes in: " << r.err;
  for (const std::string& n : names) EXPECT_NE(r.err.find(n), std::string::npos) << "no '" << n << "' in: " << r.err;
  return r.err;
}

// As above for a command that writes `out` (OUT in `args`), run twice: with no file at `out`
// (none may appear) and with an earlier one (it must stay as it was); nothing else in the
// output's folder may change either.
void expectNothingWritten(const std::string& args, const fs::path& out, const std::vector<std::string>& names) {
  const std::string earlier = "# an earlier result: left as it is\n";
  for (const bool existing : {false, true}) {
    SCOPED_TRACE(existing ? "an output file exists" : "no output file");
    fs::remove(out);
    if (existing) std::ofstream(out) << earlier;
    const auto before = contents(out.parent_path());
    expectOneLineError(replaced(args, "OUT", out.string()), names);
    EXPECT_EQ(contents(out.parent_path()), before);
    if (!existing) {
      EXPECT_FALSE(fs::exists(out));
    }
  }
  fs::remove(out);
}

// The robot's files in a fresh folder: robot.urdf with `mesh` as its arm's mesh, the arm's
// good mesh (arm.stl), a scenario, a scene, its text form and a request.
struct Robot {
  TempDir dir;
  std::string urdf_text;
  fs::path urdf, scenario, scene, text_scene, request, out_dir;
  explicit Robot(const std::string& mesh) {
    dir.write("arm.stl", test::binaryStl(test::boxTriangles(Vector3d(0, -0.05, -0.05), Vector3d(0.5, 0.05, 0.05))));
    urdf_text = replaced(kUrdf, "MESH", mesh);
    urdf = dir.write("robot.urdf", urdf_text);
    scenario = dir.write("scenario.yaml", kScenario);
    scene = dir.write("scene.yaml", kScene);
    text_scene = dir.write("scene.scene", kTextScene);
    request = dir.write("request.yaml", kRequest);
    out_dir = dir.path() / "out";
    fs::create_directories(out_dir);
  }
  std::string meshLocation() const { return urdf.string() + ":" + std::to_string(lineOf(urdf_text, "<mesh")) + ":"; }
  std::string fk() const { return "fk " + urdf.string() + " --q right_s0=0.2"; }
  std::string plan() const { return "plan " + scenario.string() + " --iterations 20 --threads 1 --out OUT"; }
  std::string import(const fs::path& scene_file, const fs::path& request_file) const {
    return "import " + scene_file.string() + (request_file.empty() ? "" : " --request " + request_file.string()) +
           " --robot " + urdf.string() + " --tips right_gripper --out OUT";
  }
};

// The good files work, so that each bad one fails for its own fault.
TEST(BadInput, TheGoodRobotLoadsThroughEveryCommand) {
  const Robot robot("arm.stl");
  const auto fk = test::run(robot.fk());
  EXPECT_EQ(fk.status, 0) << fk.err;
  EXPECT_NE(fk.out.find("right_gripper"), std::string::npos);
  const fs::path out = robot.out_dir / "result";
  const auto plan = test::run(replaced(robot.plan(), "OUT", out.string()));
  EXPECT_TRUE(plan.status == 0 || plan.status == 3) << plan.err;
  EXPECT_TRUE(fs::exists(out));
  for (const fs::path& scene : {robot.scene, robot.text_scene}) {
    fs::remove(out);
    const auto imported = test::run(replaced(robot.import(scene, robot.request), "OUT", out.string()));
    EXPECT_EQ(imported.status, 0) << imported.err;
    EXPECT_NE(test::slurp(out).find("crate"), std::string::npos);
  }
}

struct MeshCase {
  std::string name, bytes, says;
};

void expectEveryCommandRefuses(const Robot& robot, const std::string& says) {
  const std::vector<std::string> names = {robot.meshLocation(), "link 'right_upper' collision", says};
  expectOneLineError(robot.fk(), names);
  const fs::path out = robot.out_dir / "result";
  expectNothingWritten(robot.plan(), out, names);
  expectNothingWritten(robot.import(robot.scene, robot.request), out, names);
  expectNothingWritten(robot.import(robot.text_scene, ""), out, names);
}

TEST(BadInput, EveryBadCollisionMeshStopsEveryCommandThatLoadsTheRobot) {
  const std::string box = test::binaryStl(test::boxTriangles(Vector3d(0, -0.05, -0.05), Vector3d(0.5, 0.05, 0.05)));
  const std::vector<MeshCase> cases = {
      {"empty.stl", "", "the file is empty"},
      {"words.stl", "lorem ipsum dolor sit amet\nconsectetur adipiscing elit\n", "not an STL file"},
      {"picture.stl", test::pngHeader(), "not an STL file"},
      // Binary STL files whose triangle count disagrees with their size, one with a header of
      // spaces, two whose headers begin with "solid" as many exporters write (a count of 10
      // puts a newline byte right after the header).
      {"short_count.stl", test::withTriangleCount(box, 13), "not an STL file"},
      {"solid_count.stl", test::withTriangleCount(test::binaryStl(test::boxTriangles(Vector3d(0, -0.05, -0.05),
                                                                                     Vector3d(0.5, 0.05, 0.05)),
                                                                  "solid arm exported"),
                                                  11),
       "not an STL file"},
      {"solid_newline.stl", test::withTriangleCount(test::binaryStl(test::boxTriangles(Vector3d(0, -0.05, -0.05),
                                                                                       Vector3d(0.5, 0.05, 0.05)),
                                                                    "solid arm exported"),
                                                    10),
       "not an STL file"},
      // Two triangles in the plane z = 0: no volume.
      {"flat.stl", test::binaryStl({Vector3d(0, 0, 0), Vector3d(0.5, 0, 0), Vector3d(0, 0.1, 0), Vector3d(0.5, 0, 0),
                                    Vector3d(0.5, 0.1, 0), Vector3d(0, 0.1, 0)}),
       "no volume"},
  };
  for (const MeshCase& c : cases) {
    SCOPED_TRACE(c.name);
    const Robot robot(c.name);
    robot.dir.write(c.name, c.bytes);
    expectEveryCommandRefuses(robot, c.says);
  }
  SCOPED_TRACE("missing.stl");
  expectEveryCommandRefuses(Robot("missing.stl"), "no such file");
}

TEST(BadInput, AnUnreadableCollisionMeshStopsEveryCommandThatLoadsTheRobot) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root, who reads a file whatever its mode";
  const Robot robot("arm.stl");
  ASSERT_EQ(::chmod((robot.dir.path() / "arm.stl").c_str(), 0), 0);
  expectEveryCommandRefuses(robot, "cannot open");
}

struct InputCase {
  std::string label;
  bool text_scene;             // else the YAML scene
  std::string scene, request;  // the files' texts (request: with the YAML scene only)
  bool bad_request;            // else the scene is at fault
  int line;                    // the bad value's line
  std::string field;           // the YAML field's path ("" in the text format)
  std::string says;
};

// Each case twice: through the library (the error's file, line and field exactly) and through
// `safeplan import` (exit 2, one line naming them, nothing written).
TEST(BadInput, EveryBadSceneOrRequestStopsImportWithoutWriting) {
  const Robot robot("arm.stl");
  auto yaml = [&](const std::string& label, const std::string& what, const std::string& by, const std::string& field,
                  const std::string& says) {
    const std::string bad = replaced(kScene, what, by);
    return InputCase{label, false, bad, kRequest, false, lineOf(bad, by), field, says};
  };
  auto req = [&](const std::string& label, const std::string& what, const std::string& by, const std::string& field,
                 const std::string& says) {
    const std::string bad = replaced(kRequest, what, by);
    return InputCase{label, false, kScene, bad, true, lineOf(bad, by), field, says};
  };
  // The text scene with the `nth` (from 0) `what` replaced.
  auto txt = [&](const std::string& label, const std::string& what, const std::string& by, int nth, const std::string& says) {
    std::string bad = kTextScene;
    std::size_t at = 0;
    for (int i = 0; i <= nth; ++i) at = bad.find(what, i ? at + 1 : 0);
    bad.replace(at, what.size(), by);
    const int line = 1 + static_cast<int>(std::count(bad.begin(), bad.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    return InputCase{label, true, bad, "", false, line, "", says};
  };
  const std::string crate = "world.collision_objects[0]";
  const std::vector<InputCase> cases = {
      yaml("cone", "type: box", "type: cone", crate + ".primitives[0]", "'cone' is not supported"),
      yaml("unknown frame", "frame_id: right_gripper", "frame_id: left_gripper", "world.collision_objects[1].header",
           "frame 'left_gripper'"),
      yaml("scene joint", "name: [right_s0]", "name: [left_s0]", "robot_state.joint_state.name[0]", "joint 'left_s0'"),
      req("start joint", "name: [right_s0]", "name: [left_s0]", "start_state.joint_state.name[0]", "joint 'left_s0'"),
      req("goal joint", "joint_name: right_s0", "joint_name: left_s0", "goal_constraints[0].joint_constraints[0].joint_name",
          "joint 'left_s0'"),
      yaml("NaN position", "position: [1.5, 0.0, 0.0]", "position: [1.5, .nan, 0.0]", crate + ".pose.position[1]", "finite"),
      yaml("inf position", "position: [1.5, 0.0, 0.0]", "position: [-.inf, 0.0, 0.0]", crate + ".pose.position[0]", "finite"),
      yaml("NaN orientation", "orientation: [0, 0, 0, 1]}\n      prim", "orientation: [0, 0, .NaN, 1]}\n      prim",
           crate + ".pose.orientation[2]", "finite"),
      yaml("inf orientation", "orientation: [0, 0, 0, 1]}\n      prim", "orientation: [0, 0, 0, .inf]}\n      prim",
           crate + ".pose.orientation[3]", "finite"),
      yaml("NaN primitive position", "position: [0, 0, 0.1]", "position: [0, 0, .nan]",
           crate + ".primitive_poses[0].position[2]", "finite"),
      yaml("inf primitive orientation", "[{position: [0, 0, 0.1], orientation: [0, 0, 0, 1]}]",
           "[{position: [0, 0, 0.1], orientation: [.inf, 0, 0, 1]}]", crate + ".primitive_poses[0].orientation[0]", "finite"),
      yaml("NaN scene state", "position: [0.0]", "position: [.nan]", "robot_state.joint_state.position[0]", "finite"),
      req("NaN start", "position: [-0.5]", "position: [.nan]", "start_state.joint_state.position[0]", "finite"),
      req("inf start", "position: [-0.5]", "position: [.inf]", "start_state.joint_state.position[0]", "finite"),
      req("NaN goal", "position: 0.5}", "position: .nan}", "goal_constraints[0].joint_constraints[0].position", "finite"),
      req("inf goal", "position: 0.5}", "position: -.inf}", "goal_constraints[0].joint_constraints[0].position", "finite"),
      txt("text cone", "box", "cone", 0, "shape 'cone' of object 'crate' is not supported"),
      txt("text NaN position", "1.5 0 0", "1.5 nan 0", 0, "the object's position must be finite numbers"),
      txt("text inf position", "1.5 0 0", "inf 0 0", 0, "the object's position must be finite numbers"),
      txt("text NaN orientation", "0 0 0 1", "0 0 0 nan", 0, "the object's orientation (x y z w) must be finite numbers"),
      txt("text inf orientation", "0 0 0 1", "0 -inf 0 1", 0, "the object's orientation (x y z w) must be finite numbers"),
      txt("text NaN dimensions", "0.2 0.2 0.2", "0.2 NaN 0.2", 0, "the shape's dimensions must be finite numbers"),
      txt("text NaN shape position", "0 0 0.1", "0 0 nan", 0, "the shape's position must be finite numbers"),
      txt("text inf shape orientation", "0 0 0 1", "0 0 0 infinity", 1,
          "the shape's orientation (x y z w) must be finite numbers"),
  };
  const RobotModel model = RobotModel::fromUrdfFile(robot.urdf.string());
  const fs::path out = robot.out_dir / "imported.yaml";
  for (const InputCase& c : cases) {
    SCOPED_TRACE(c.label);
    const fs::path scene = c.text_scene ? robot.text_scene : robot.scene;
    robot.dir.write(scene.filename().string(), c.scene);
    if (!c.text_scene) robot.dir.write("request.yaml", c.request);
    const std::string bad_file = (c.bad_request ? robot.request : scene).string();

    const InputError e = test::expectInputError([&] {
      MoveItProblem problem = readMoveItScene(scene.string(), model);
      if (!c.text_scene) readMoveItRequest(robot.request.string(), model, problem);
    });
    EXPECT_EQ(e.source(), bad_file) << e.what();
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();

    std::vector<std::string> names = {bad_file + ":" + std::to_string(c.line) + ": ", c.says};
    if (!c.field.empty()) names.push_back(": " + c.field + ": ");
    expectNothingWritten(robot.import(scene, c.text_scene ? fs::path() : robot.request), out, names);
  }
}

}  // namespace
}  // namespace safeplan
