// Every bad-input path of the foundation: one InputError naming the file (and the line or
// field) and what is wrong.
#include <gtest/gtest.h>

#include <limits>
#include <ostream>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "safeplan/model/configuration.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/scenario/scene.hpp"
#include "safeplan/model/self_collision.hpp"
#include "input_support.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

namespace fs = std::filesystem;

using test::expectInputError;
using test::TempDir;

const char* kTwoLinkUrdf = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <link name="arm">
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>
)";

TEST(UrdfErrors, MalformedXmlNamesFileAndLine) {
  TempDir dir;
  const std::string path = dir.write("bad.urdf", "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n");
  const InputError e = expectInputError([&] { RobotModel::fromUrdfFile(path); });
  EXPECT_EQ(e.source(), path);
  EXPECT_GT(e.line(), 0);
  EXPECT_NE(std::string(e.what()).find("malformed XML"), std::string::npos) << e.what();
}

// TinyXML 2.6.2 steps over a multi-byte character by the length its lead byte announces,
// without looking for the end: a lead byte cut short by the end of the text made it read past
// the buffer (fuzz_urdf, CI of stop 23), and one cut short by a NUL made it skip the NUL and
// read on. Both, and a NUL that would silently end the document early, are one error naming
// the line and column, before TinyXML sees the text; valid UTF-8 loads as before.
template <std::size_t N>
std::string bytes(const char (&literal)[N]) {  // a literal with NULs in it, whole
  return std::string(literal, N - 1);
}

TEST(UrdfErrors, TextThatIsNotUtf8IsOneErrorNamingLineAndColumn) {
  TempDir dir;
  const auto error = [&](const std::string& name, const std::string& urdf) {
    const std::string path = dir.write(name, urdf);
    const InputError e = expectInputError([&] { RobotModel::fromUrdfFile(path); });
    EXPECT_EQ(e.source(), path);
    return e;
  };
  const InputError cut = error("cut.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"b\xe4");
  EXPECT_EQ(cut.line(), 3);
  EXPECT_NE(std::string(cut.what()).find("byte 0xe4 (not UTF-8) at column 16"), std::string::npos) << cut.what();

  // Before: TinyXML jumped over the NUL and the 'x' to the closing quote and loaded a robot
  // named "a\xe4" with its link.
  const InputError skipped =
      error("skip.urdf", bytes("<?xml version=\"1.0\"?>\n<robot name=\"a\xe4\0x\"><link name=\"b\"/></robot>\n"));
  EXPECT_EQ(skipped.line(), 2);
  EXPECT_NE(std::string(skipped.what()).find("byte 0xe4 (not UTF-8) at column 15"), std::string::npos)
      << skipped.what();

  // Before: TinyXML stopped at the NUL and the second robot was dropped without a word.
  const InputError nul = error("nul.urdf", bytes("<robot name=\"r\"><link name=\"b\"/></robot>\n\0<robot name=\"s\"/>\n"));
  EXPECT_EQ(nul.line(), 2);
  EXPECT_NE(std::string(nul.what()).find("a NUL byte at column 1"), std::string::npos) << nul.what();

  const std::string names = dir.write("names.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"\xe3\x83\xad\xe3\x83\x9c\">"
                                                    "<link name=\"caf\xc3\xa9\"/></robot>\n");
  EXPECT_EQ(RobotModel::fromUrdfFile(names).name(), "\xe3\x83\xad\xe3\x83\x9c");
}

TEST(UrdfErrors, MissingFileIsNamed) {
  const InputError e = expectInputError([] { RobotModel::fromUrdfFile("/nonexistent/robot.urdf"); });
  EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
}

TEST(UrdfErrors, MissingCollisionMeshIsNamedWithItsLinkAndLine) {
  TempDir dir;
  std::string urdf = kTwoLinkUrdf;
  urdf.replace(urdf.find("<cylinder radius=\"0.05\" length=\"0.2\"/>"), 38, "<mesh filename=\"meshes/arm.stl\"/>");
  const std::string path = dir.write("mesh.urdf", urdf);
  const InputError e = expectInputError([&] { RobotModel::fromUrdfFile(path); });
  const std::string what = e.what();
  EXPECT_EQ(e.source(), path);
  EXPECT_EQ(e.line(), 5);
  EXPECT_NE(what.find("link 'arm'"), std::string::npos) << what;
  EXPECT_NE(what.find("meshes/arm.stl"), std::string::npos) << what;
  EXPECT_NE(what.find("no such file"), std::string::npos) << what;
}

TEST(UrdfErrors, InvalidModelIsReported) {
  TempDir dir;
  std::string urdf = kTwoLinkUrdf;
  urdf.replace(urdf.find("<child link=\"arm\"/>"), 19, "<child link=\"missing\"/>");
  const std::string path = dir.write("invalid.urdf", urdf);
  const InputError e = expectInputError([&] { RobotModel::fromUrdfFile(path); });
  EXPECT_EQ(e.source(), path);
  EXPECT_NE(std::string(e.what()).find("invalid URDF"), std::string::npos) << e.what();
}

TEST(ConfigurationErrors, UnknownJointAndOutOfLimitsValues) {
  TempDir dir;
  const std::string path = dir.write("two.urdf", kTwoLinkUrdf);
  const RobotModel model = RobotModel::fromUrdfFile(path);
  EXPECT_NO_THROW(modelConfiguration(model, parseJointAssignments("j1=0.5", path, "--q"), "--q"));
  InputError e = expectInputError([&] { modelConfiguration(model, parseJointAssignments("j9=0.1", path, "--q"), "--q"); });
  EXPECT_NE(std::string(e.what()).find("unknown joint 'j9'"), std::string::npos) << e.what();
  EXPECT_EQ(e.field(), "--q");
  e = expectInputError([&] { modelConfiguration(model, parseJointAssignments("j1=1.5", path, "--q"), "--q"); });
  EXPECT_NE(std::string(e.what()).find("outside its limits"), std::string::npos) << e.what();
  EXPECT_EQ(e.source(), path);
  e = expectInputError([&] { parseJointAssignments("j1=abc", path, "--q"); });
  EXPECT_NE(std::string(e.what()).find("expected a number"), std::string::npos) << e.what();
  e = expectInputError([&] { parseJointAssignments("j1", path, "--q"); });
  EXPECT_NE(std::string(e.what()).find("NAME=VALUE"), std::string::npos) << e.what();
  e = expectInputError([&] { modelConfiguration(model, parseJointAssignments("base=0.1", path, "--q"), "--q"); });
  EXPECT_NE(std::string(e.what()).find("unknown joint 'base'"), std::string::npos) << e.what();
  e = expectInputError([&] { parseJointAssignments("j1=0.1,j1=0.2", path, "--q"); });
  EXPECT_NE(std::string(e.what()).find("given twice"), std::string::npos) << e.what();
}

// Scene files: each case is a scene text and the field the error must name.
struct SceneCase {
  const char* name;
  const char* text;
  const char* field;
  const char* message_part;
  int line;
};

const char* kSceneHead = "robot: {urdf: two.urdf, base: base, tips: [arm]}\n";

// gtest prints a parameter with this (and not as a dump of its bytes).
void PrintTo(const SceneCase& c, std::ostream* os) { *os << c.name; }

class SceneErrors : public ::testing::TestWithParam<SceneCase> {};

TEST_P(SceneErrors, NameFileLineAndField) {
  const SceneCase& c = GetParam();
  TempDir dir;
  dir.write("two.urdf", kTwoLinkUrdf);
  const std::string path = dir.write("scene.yaml", c.text);
  const InputError e = expectInputError([&] { loadScene(path); });
  EXPECT_EQ(e.source(), path) << e.what();
  EXPECT_EQ(e.field(), c.field) << e.what();
  EXPECT_EQ(e.line(), c.line) << e.what();
  EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SceneErrors,
    ::testing::Values(
        SceneCase{"malformed", "robot: {urdf: two.urdf\nobstacles: [\n", "", "malformed YAML", 2},
        SceneCase{"unknown_top_key", "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacle: []\n", "obstacle",
                  "unknown key", 2},
        SceneCase{"missing_robot", "obstacles: []\n", "robot", "missing required field", 1},
        SceneCase{"missing_urdf_file", "robot: {urdf: nothere.urdf, base: base, tips: [arm]}\n", "robot.urdf",
                  "does not exist", 1},
        SceneCase{"unknown_base", "robot: {urdf: two.urdf, base: nope, tips: [arm]}\n", "robot.base", "not in", 1},
        SceneCase{"unknown_tip", "robot: {urdf: two.urdf, base: base, tips: [arm, hand]}\n", "robot.tips[1]", "not in",
                  1},
        SceneCase{"tip_not_below_base", "robot: {urdf: two.urdf, base: arm, tips: [base]}\n", "robot.tips",
                  "not a descendant", 1},
        SceneCase{"tips_not_list", "robot: {urdf: two.urdf, base: base, tips: arm}\n", "robot.tips", "expected a list",
                  1},
        SceneCase{"unknown_obstacle_key",
                  "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacles:\n  - {name: a, category: object, "
                  "shape: sphere, radius: 0.1, position: [1, 0, 0], colour: red}\n",
                  "obstacles[0].colour", "unknown key", 3},
        SceneCase{"bad_category",
                  "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacles:\n  - {name: a, category: chair, "
                  "shape: sphere, radius: 0.1, position: [1, 0, 0]}\n",
                  "obstacles[0].category", "unknown category", 3},
        SceneCase{"bad_shape",
                  "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacles:\n  - {name: a, category: object, "
                  "shape: cone, radius: 0.1, position: [1, 0, 0]}\n",
                  "obstacles[0].shape", "unknown shape", 3},
        SceneCase{"missing_radius",
                  "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacles:\n  - {name: a, category: object, "
                  "shape: sphere, position: [1, 0, 0]}\n",
                  "obstacles[0].radius", "missing required field", 3},
        SceneCase{"wrong_type",
                  "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacles:\n  - {name: a, category: object, "
                  "shape: sphere, radius: big, position: [1, 0, 0]}\n",
                  "obstacles[0].radius", "expected a finite number", 3},
        SceneCase{"negative_size",
                  "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacles:\n  - {name: a, category: object, "
                  "shape: box, size: [0.1, -0.2, 0.1], position: [1, 0, 0]}\n",
                  "obstacles[0].size", "positive", 3},
        // Issue 13, item 18: the value as six digits, not the 309 of std::to_string.
        SceneCase{"huge_negative_radius",
                  "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacles:\n  - {name: a, category: object, "
                  "shape: sphere, radius: -1.7976931348623157e308, position: [1, 0, 0]}\n",
                  "obstacles[0].radius", "found -1.79769e+308", 3},
        SceneCase{"short_position",
                  "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacles:\n  - {name: a, category: object, "
                  "shape: sphere, radius: 0.1, position: [1, 0]}\n",
                  "obstacles[0].position", "list of 3 numbers", 3},
        SceneCase{"bad_quaternion",
                  "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacles:\n  - {name: a, category: object, "
                  "shape: sphere, radius: 0.1, position: [1, 0, 0], quaternion: [0, 0, 0, 2]}\n",
                  "obstacles[0].quaternion", "unit norm", 3},
        SceneCase{"weight_out_of_range",
                  "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacles:\n  - {name: a, category: head, "
                  "shape: sphere, radius: 0.1, position: [1, 0, 0], weight: 1.5}\n",
                  "obstacles[0].weight", "(0, 1]", 3},
        SceneCase{"duplicate_name",
                  "robot: {urdf: two.urdf, base: base, tips: [arm]}\nobstacles:\n  - {name: a, category: object, "
                  "shape: sphere, radius: 0.1, position: [1, 0, 0]}\n  - {name: a, category: object, shape: sphere, "
                  "radius: 0.1, position: [2, 0, 0]}\n",
                  "obstacles[1].name", "duplicate", 4}),
    [](const ::testing::TestParamInfo<SceneCase>& info) { return std::string(info.param.name); });

TEST(SceneLoading, WeightsDefaultToTheCategoryFactor) {
  TempDir dir;
  dir.write("two.urdf", kTwoLinkUrdf);
  const std::string path = dir.write(
      "scene.yaml", std::string(kSceneHead) +
                        "obstacles:\n"
                        "  - {name: o, category: object, shape: box, size: [0.1, 0.1, 0.1], position: [1, 0, 0]}\n"
                        "  - {name: l, category: limb, shape: capsule, radius: 0.05, length: 0.3, position: [1, 1, 0]}\n"
                        "  - {name: t, category: torso, shape: cylinder, radius: 0.15, length: 0.5, position: [1, 2, 0]}\n"
                        "  - {name: h, category: head, shape: sphere, radius: 0.1, position: [1, 3, 0]}\n"
                        "  - {name: w, category: head, shape: sphere, radius: 0.1, position: [1, 4, 0], weight: 0.3}\n");
  const Scene scene = loadScene(path);
  ASSERT_EQ(scene.obstacles.size(), 5u);
  EXPECT_DOUBLE_EQ(scene.obstacles[0].weight, 1.0);
  EXPECT_DOUBLE_EQ(scene.obstacles[1].weight, 0.8);
  EXPECT_DOUBLE_EQ(scene.obstacles[2].weight, 0.6);
  EXPECT_DOUBLE_EQ(scene.obstacles[3].weight, 0.5);
  EXPECT_DOUBLE_EQ(scene.obstacles[4].weight, 0.3);
  EXPECT_EQ(scene.group->jointNames(), std::vector<std::string>{"j1"});
}

TEST(SceneLoading, RpyFollowsTheUrdfConvention) {
  TempDir dir;
  dir.write("two.urdf", kTwoLinkUrdf);
  const std::string path = dir.write(
      "scene.yaml", std::string(kSceneHead) +
                        "obstacles:\n"
                        "  - {name: a, category: object, shape: box, size: [0.1, 0.2, 0.3], position: [1, 2, 3], "
                        "rpy: [0.1, 0.2, 0.3]}\n"
                        "  - {name: b, category: object, shape: box, size: [0.1, 0.2, 0.3], position: [1, 2, 3], "
                        "quaternion: [0.0342708, 0.1060205, 0.1435722, 0.9833474]}\n");
  const Scene scene = loadScene(path);
  // Both describe the same orientation (quaternion of rpy (0.1, 0.2, 0.3), computed by hand).
  EXPECT_TRUE(scene.obstacles[0].root_T_obstacle.isApprox(scene.obstacles[1].root_T_obstacle, 1e-6));
  EXPECT_TRUE(scene.obstacles[0].root_T_obstacle.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(ExemptionErrors, UnknownLinkAndUnknownKey) {
  TempDir dir;
  const std::string urdf = dir.write("two.urdf", kTwoLinkUrdf);
  const RobotModel model = RobotModel::fromUrdfFile(urdf);
  std::string path = dir.write("ex.yaml", "urdf: two.urdf\nexempt:\n  - {links: [base, elbow], reason: x}\n");
  InputError e = expectInputError([&] { loadSelfCollisionExemptions(path, model); });
  EXPECT_EQ(e.field(), "exempt[0].links[1]");
  EXPECT_EQ(e.line(), 3);
  path = dir.write("ex2.yaml", "urdf: two.urdf\nexempt:\n  - {links: [base, arm], why: x}\n");
  e = expectInputError([&] { loadSelfCollisionExemptions(path, model); });
  EXPECT_EQ(e.field(), "exempt[0].why");
}

TEST(NumberText, SixSignificantDigitsWithAnExponentWhereShorter) {
  EXPECT_EQ(numberText(0.01), "0.01");
  EXPECT_EQ(numberText(-1.7976931348623157e308), "-1.79769e+308");
  EXPECT_EQ(numberText(3600.0), "3600");
  EXPECT_EQ(numberText(1e-300), "1e-300");
  EXPECT_EQ(numberText(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(numberText(-std::numeric_limits<double>::infinity()), "-inf");
}

}  // namespace
}  // namespace safeplan

namespace safeplan {
namespace {

// One line, whatever the input holds (issue 13, item 16): control characters and bytes that
// are not UTF-8 escaped, valid UTF-8 (a name in another script) kept, and a second pass a no-op.
TEST(PrintableLine, EscapesControlsAndInvalidUtf8AndKeepsTextAsItIs) {
  EXPECT_EQ(printableLine("plain: text"), "plain: text");
  EXPECT_EQ(printableLine("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa4\x96"), "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa4\x96");
  EXPECT_EQ(printableLine("a\nb\tc\rd\x07" "e\x7f"), "a\\nb\\tc\\rd\\x07e\\x7f");
  EXPECT_EQ(printableLine("\xff\xfe"), "\\xff\\xfe");
  EXPECT_EQ(printableLine("\xc3"), "\\xc3");                  // cut short
  EXPECT_EQ(printableLine("\xc0\xaf"), "\\xc0\\xaf");         // overlong '/'
  EXPECT_EQ(printableLine("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a surrogate
  EXPECT_EQ(printableLine(std::string("a\0b", 3)), "a\\x00b");
  const std::string once = printableLine("x\n\xff\xc3\xa9");
  EXPECT_EQ(printableLine(once), once);
  const InputError e("fi\nle.yaml", 3, "ke\ty", "bad \xff value");
  EXPECT_STREQ(e.what(), "fi\\nle.yaml:3: ke\\ty: bad \\xff value");
}

}  // namespace
}  // namespace safeplan
