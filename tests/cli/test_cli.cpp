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

#include "cli_support.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using safeplan::test::expectBadInput;
using safeplan::test::run;

const std::string kNeutral = "right_s0=0,right_s1=-0.55,right_e0=0,right_e1=0.75,right_w0=0,right_w1=1.26,right_w2=0";

TEST(Cli, FkPrintsEveryLinkInTheRootFrame) {
  const auto r = run("fk " + safeplan::test::baxterUrdf() + " --q " + kNeutral);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frame"], "base");
  // FACTS §6 at neutral: Rethink's right_gripper frame (0.025 past the hand) at (0.635883,
  // -0.830885, 0.194505) with z axis (0.0782, -0.0782, -0.9939); the complete model's tool frame
  // is 0.1327 m further along that axis (between the fingertips).
  const auto& g = j["links"]["right_gripper"];
  EXPECT_NEAR(g["position"][0].get<double>(), 0.635883 + 0.1327 * 0.0782, 1e-4);
  EXPECT_NEAR(g["position"][1].get<double>(), -0.830885 - 0.1327 * 0.0782, 1e-4);
  EXPECT_NEAR(g["position"][2].get<double>(), 0.194505 - 0.1327 * 0.9939, 1e-4);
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

// The path the tests give `cost`: the balloons scenario's start, two waypoints, its goal.
std::string writePath(const std::string& rows) {
  const fs::path p = fs::temp_directory_path() / ("safeplan-path-" + std::to_string(::getpid()) + ".json");
  std::ofstream(p) << "{\"joint_names\": [\"right_s0\",\"right_s1\",\"right_e0\",\"right_e1\",\"right_w0\","
                      "\"right_w1\",\"right_w2\"], \"path\": " << rows << "}";
  return p.string();
}
// balloons.yaml's start and goal (read from the file) and, between them, two waypoints of one
// of the planner's paths (plan --seed 2 --time 2) that keep the three segments free of the
// balloons.
std::string balloonsPath() {
  const safeplan::Scenario sc = safeplan::loadScenario(safeplan::test::sourcePath("scenarios/balloons.yaml"));
  std::ostringstream rows;
  rows << "[" << safeplan::test::jsonRow(sc.start)
       << ",[0.5959,0.3939,0.7711,1.4476,2.3161,0.9399,1.892],[0.2337,0.4786,-0.0839,1.839,2.4195,0.8438,1.6554],"
       << safeplan::test::jsonRow(sc.goal.joints) << "]";
  return rows.str();
}

TEST(Cli, CostPrintsStatesSegmentsAndThePathCost) {
  const std::string path = writePath(balloonsPath());
  const auto r = run("cost " + safeplan::test::sourcePath("scenarios/balloons.yaml") + " --path " + path);
  fs::remove(path);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["valid"].get<bool>());
  ASSERT_EQ(j["states"].size(), 4u);
  ASSERT_EQ(j["segments"].size(), 3u);
  double worst_c = 1e9, worst_a = 0.0;
  for (const auto& s : j["segments"]) {
    worst_c = std::min(worst_c, s["cost"]["weighted_clearance"].get<double>());
    worst_a = std::max(worst_a, s["cost"]["awareness"].get<double>());
  }
  EXPECT_DOUBLE_EQ(j["cost"]["weighted_clearance"].get<double>(), worst_c);
  EXPECT_DOUBLE_EQ(j["cost"]["weighted_clearance"].get<double>(),
                   j["cost"]["clearance"].get<double>() * j["cost"]["weight"].get<double>());
  EXPECT_DOUBLE_EQ(j["cost"]["awareness"].get<double>(), worst_a);
  EXPECT_GT(worst_a, 0.0);  // alice and bob are within 2 m and do not see every state head on
  EXPECT_TRUE(j["cost"].contains("weighted_clearance_layer2"));
  EXPECT_TRUE(j["cost"].contains("awareness_layer2"));
}

TEST(Cli, AwarenessGridWritesOneColumnPerPersonAndTheWorst) {
  const fs::path out = fs::temp_directory_path() / ("safeplan-grid-" + std::to_string(::getpid()) + ".csv");
  const auto r = run("awareness-grid " + safeplan::test::sourcePath("scenarios/balloons.yaml") +
                     " --resolution 0.2 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "x,y,z,alice,bob,worst");
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line); ++rows) {
    std::stringstream ss(line);
    std::vector<double> v;
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 6u);
    EXPECT_DOUBLE_EQ(v[5], std::max(v[3], v[4]));
    EXPECT_GE(v[5], 0.0);
    EXPECT_LE(v[5], 3.1416);
  }
  EXPECT_EQ(rows, nlohmann::json::parse(r.out)["points"].get<std::size_t>());
  fs::remove(out);
}

TEST(Cli, BadInputExitsWithStatus2AndOneLine) {
  const std::string urdf = safeplan::test::baxterUrdf();
  const std::string scene = safeplan::test::sourcePath("scenarios/default.yaml");
  // The scene's own robot, the complete model.
  const std::string scene_urdf = safeplan::test::sourcePath("scenarios/robots/baxter/baxter.urdf");
  expectBadInput("fk " + urdf + " --q right_s9=0.1", urdf, "unknown joint 'right_s9'");
  expectBadInput("fk " + urdf + " --q right_s0=2.5", urdf, "outside its limits");
  expectBadInput("fk " + urdf + " --q torso_t0=0.1", urdf, "is fixed and takes no value");
  expectBadInput("fk " + urdf + " --q right_s0=abc", urdf, "expected a number");
  expectBadInput("fk /nonexistent.urdf", "/nonexistent.urdf", "cannot open");
  expectBadInput("distance " + scene + " --q right_e1=-1", scene_urdf, "outside its limits");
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
  expectBadInput("clearance " + scene + " --from right_s0=0 --to right_s0=9", scene_urdf, "outside its limits");
  expectBadInput("clearance " + scene + " --from left_s0=0.1 --to right_s0=0.1", scene, "not in the group");

  const std::string balloons = safeplan::test::sourcePath("scenarios/balloons.yaml");
  std::string path = writePath("[[0.1,0.2]]");
  expectBadInput("cost " + balloons + " --path " + path, path + ": path[0]", "7 joint values");
  path = writePath("[[0.1,0.2,0.3,0.4,0.5,0.6,9.0]]");
  expectBadInput("cost " + balloons + " --path " + path, path + ": path[0][6]", "outside its limits");
  fs::remove(path);
  expectBadInput("cost " + balloons + " --path /nonexistent/path.json", "/nonexistent/path.json", "cannot open");
  expectBadInput("awareness-grid " + balloons + " --out /nonexistent/dir/grid.csv", "/nonexistent/dir/grid.csv",
                 "cannot write");

  const auto r = run("distance " + scene + " --model fuzzy");
  EXPECT_EQ(r.status, 2);
  const auto none = run("");
  EXPECT_EQ(none.status, 2);
}

}  // namespace
