// The command-line tool end to end: JSON on success, one error line and exit status 2 on
// bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

struct RunResult {
  int status = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

RunResult run(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("safeplan-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = std::string(SAFEPLAN_CLI) + " " + args + " >" + (dir / "out").string() + " 2>" +
                          (dir / "err").string();
  const int raw = std::system(cmd.c_str());
  RunResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(dir / "out");
  r.err = slurp(dir / "err");
  fs::remove_all(dir);
  return r;
}

const std::string kNeutral = "right_s0=0,right_s1=-0.55,right_e0=0,right_e1=0.75,right_w0=0,right_w1=1.26,right_w2=0";

TEST(Cli, FkPrintsEveryLinkInTheRootFrame) {
  const auto r = run("fk " + safeplan::test::baxterUrdf() + " --q " + kNeutral);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frame"], "base");
  const auto& g = j["links"]["right_gripper"];
  EXPECT_NEAR(g["position"][0].get<double>(), 0.635883, 1e-5);
  EXPECT_NEAR(g["position"][1].get<double>(), -0.830885, 1e-5);
  EXPECT_NEAR(g["position"][2].get<double>(), 0.194505, 1e-5);
  EXPECT_EQ(g["quaternion"].size(), 4u);
  EXPECT_TRUE(j["links"].contains("left_gripper"));
  EXPECT_TRUE(j["links"].contains("pedestal"));
}

TEST(Cli, DistancePrintsPairsAndTheClosestOne) {
  for (const std::string model : {"spheres", "exact"}) {
    const auto r = run("distance " + safeplan::test::sourcePath("scenarios/default.yaml") + " --q " + kNeutral +
                       " --model " + model);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["model"], model);
    EXPECT_GT(j["min_distance"].get<double>(), 0.0);
    EXPECT_FALSE(j["in_collision"].get<bool>());
    EXPECT_FALSE(j["self_collision"].get<bool>());
    ASSERT_FALSE(j["pairs"].empty());
    double smallest = 1e9;
    for (const auto& p : j["pairs"]) smallest = std::min(smallest, p["distance"].get<double>());
    EXPECT_DOUBLE_EQ(smallest, j["min_distance"].get<double>());
    EXPECT_TRUE(j["closest"].contains("link"));
    EXPECT_TRUE(j["closest"].contains("obstacle"));
  }
}

TEST(Cli, ClearancePrintsTheMostDangerousPairOfASegment) {
  const std::string scene = safeplan::test::sourcePath("scenarios/default.yaml");
  const auto r = run("clearance " + scene + " --from " + kNeutral + " --to right_s0=0.2,right_s1=-0.55,right_e1=0.75,right_w1=1.26");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["collision"].get<bool>());
  EXPECT_GT(j["clearance"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["weighted_clearance"].get<double>(), j["clearance"].get<double>() * j["weight"].get<double>());
  EXPECT_TRUE(j["link"].is_string());
  EXPECT_TRUE(j["obstacle"].is_string());
  EXPECT_GT(j["evaluations"].get<int>(), 0);
  // The segment's clearance is at most the distance at its start state.
  const auto d = nlohmann::json::parse(run("distance " + scene + " --q " + kNeutral).out);
  EXPECT_LE(j["clearance"].get<double>(), d["min_distance"].get<double>() + 1e-12);
}

// Bad input: status 2, a single line on stderr naming the file and what is wrong.
void expectBadInput(const std::string& args, const std::string& names_file, const std::string& says) {
  const auto r = run(args);
  EXPECT_EQ(r.status, 2) << args;
  EXPECT_TRUE(r.out.empty()) << "partial output on error: " << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(names_file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
}

TEST(Cli, BadInputExitsWithStatus2AndOneLine) {
  const std::string urdf = safeplan::test::baxterUrdf();
  const std::string scene = safeplan::test::sourcePath("scenarios/default.yaml");
  expectBadInput("fk " + urdf + " --q right_s9=0.1", urdf, "unknown joint 'right_s9'");
  expectBadInput("fk " + urdf + " --q right_s0=2.5", urdf, "outside its limits");
  expectBadInput("fk " + urdf + " --q torso_t0=0.1", urdf, "is fixed and takes no value");
  expectBadInput("fk " + urdf + " --q right_s0=abc", urdf, "expected a number");
  expectBadInput("fk /nonexistent.urdf", "/nonexistent.urdf", "cannot open");
  expectBadInput("distance " + scene + " --q right_e1=-1", urdf, "outside its limits");
  expectBadInput("distance /nonexistent.yaml", "/nonexistent.yaml", "cannot open");

  const fs::path dir = fs::temp_directory_path() / ("safeplan-cli-bad-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string bad_scene = (dir / "bad.yaml").string();
  std::ofstream(bad_scene) << "robot: {urdf: " << urdf << ", base: base, tips: [right_gripper]}\nobstacles:\n"
                           << "  - {name: a, category: object, shape: sphere, radius: -1, position: [1, 0, 0]}\n";
  expectBadInput("distance " + bad_scene, bad_scene + ":3: obstacles[0].radius", "positive");
  const std::string bad_urdf = (dir / "bad.urdf").string();
  std::ofstream(bad_urdf) << "<robot name='x'>\n<link name='a'>\n</robot>\n";
  expectBadInput("fk " + bad_urdf, bad_urdf + ":", "malformed XML");
  fs::remove_all(dir);

  expectBadInput("clearance " + scene + " --from right_s0=0 --to right_s0=0.1 --epsilon 0", scene, "--epsilon");
  expectBadInput("clearance " + scene + " --from right_s0=0 --to right_s0=9", urdf, "outside its limits");
  expectBadInput("clearance " + scene + " --from left_s0=0.1 --to right_s0=0.1", scene, "not in the group");

  const auto r = run("distance " + scene + " --model fuzzy");
  EXPECT_EQ(r.status, 2);
  const auto none = run("");
  EXPECT_EQ(none.status, 2);
}

}  // namespace
