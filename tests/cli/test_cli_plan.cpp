// safeplan plan end to end: PLAN.json with every field, its cost equal to what `safeplan
// cost` recomputes, exit status 3 when unsolved, 2 on bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "cli_support.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "test_support.hpp"

namespace safeplan::test {
namespace {

namespace fs = std::filesystem;

fs::path tempFile(const std::string& name) {
  return fs::temp_directory_path() / ("safeplan-plan-" + std::to_string(::getpid()) + "-" + name);
}

TEST(CliPlan, WritesPlanJsonWhoseCostSafeplanCostRecomputes) {
  const std::string detour = sourcePath("scenarios/detour.yaml");  // solves in 120 iterations
  const fs::path out = tempFile("plan.json");
  const auto r = run("plan " + detour + " --threads 1 --iterations 120 --time 60 --seed 5 --alpha 0.6,0.4 --out " +
                     out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["scenario"], detour);
  EXPECT_EQ(j["planner"], "birrtstar");
  EXPECT_EQ(j["seed"], 5);
  EXPECT_TRUE(j["solved"].get<bool>());
  EXPECT_GE(j["first_solution_time"].get<double>(), 0.0);
  const auto& settings = j["settings"];
  EXPECT_EQ(settings["iterations"], 120);
  EXPECT_EQ(settings["threads"], 1);
  EXPECT_DOUBLE_EQ(settings["alpha"][0].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(settings["alpha"][1].get<double>(), 0.4);
  EXPECT_EQ(settings["features"].size(), 7u);
  for (const auto& [name, on] : settings["features"].items()) EXPECT_TRUE(on.get<bool>()) << name;
  ASSERT_EQ(j["joint_names"].size(), 7u);
  ASSERT_GE(j["path"].size(), 2u);
  for (const auto& q : j["path"]) EXPECT_EQ(q.size(), 7u);
  EXPECT_GT(j["path_length"].get<double>(), 0.0);
  ASSERT_FALSE(j["timeline"].empty());
  EXPECT_TRUE(j["timeline"].back()["solved"].get<bool>());
  EXPECT_EQ(j["counters"]["iterations"], 120);
  const auto& cost = j["cost"];
  for (const char* key : {"clearance", "weighted_clearance", "weighted_clearance_layer2", "awareness", "awareness_layer2",
                          "weight", "link", "obstacle"}) {
    EXPECT_TRUE(cost.contains(key)) << key;
  }

  // The same path scored again from the file, by the command users have for it.
  const auto c = run("cost " + detour + " --path " + out.string());
  ASSERT_EQ(c.status, 0) << c.err;
  const auto recomputed = nlohmann::json::parse(c.out)["cost"];
  for (const char* key : {"clearance", "weighted_clearance", "weighted_clearance_layer2", "awareness", "awareness_layer2",
                          "weight"}) {
    EXPECT_DOUBLE_EQ(recomputed[key].get<double>(), cost[key].get<double>()) << key;
  }
  EXPECT_EQ(recomputed["obstacle"], cost["obstacle"]);
  fs::remove(out);
}

// What the batch layer reads from PLAN.json besides the path.
TEST(CliPlan, WritesTheReferenceProfileCostFromTheGoalCpuTimeAndScoredTimelines) {
  const std::string detour = sourcePath("scenarios/detour.yaml");  // solves in 120 iterations
  const fs::path out = tempFile("reference.json");
  const auto r = run("plan " + detour + " --threads 1 --iterations 150 --time 60 --seed 5 --reference 0.05,0.6 --out " +
                     out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(j["settings"]["reference"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["settings"]["reference"][0].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(j["settings"]["reference"][1].get<double>(), 0.6);
  EXPECT_GE(j["cpu_time"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["cost_from_goal"]["weighted_clearance"].get<double>(), j["cost"]["weighted_clearance"].get<double>());
  EXPECT_DOUBLE_EQ(j["cost_from_goal"]["awareness"].get<double>(), j["cost"]["awareness"].get<double>());
  const auto& profile = j["profile"];
  ASSERT_GT(profile.size(), j["path"].size());
  EXPECT_EQ(profile[0]["s"].get<double>(), 0.0);
  for (std::size_t i = 1; i < profile.size(); ++i) {
    EXPECT_GE(profile[i]["s"].get<double>(), profile[i - 1]["s"].get<double>());
    EXPECT_GE(profile[i]["weighted_clearance"].get<double>(), j["cost"]["weighted_clearance"].get<double>() - 1e-9);
  }
  for (const char* counter : {"states_generated", "rewire_skipped"}) {
    EXPECT_TRUE(j["counters"].contains(counter)) << counter;
  }
  const auto& last = j["timeline"].back();
  // The timeline is the planner's, before the shortening (on by default).
  EXPECT_DOUBLE_EQ(last["cost"]["weighted_clearance"].get<double>(),
                   j["shortening"]["raw_cost"]["weighted_clearance"].get<double>());
  EXPECT_TRUE(last["g_score"].is_number());
  fs::remove(out);

  // A baseline's timeline is scored the same way (on detour.yaml, which RRT* solves in 400
  // iterations; balloons.yaml's ring of balloons takes it far longer).
  const fs::path base = tempFile("reference-rrtstar.json");
  const auto b = run("plan " + sourcePath("scenarios/detour.yaml") + " --planner rrtstar --iterations 400 --time 60 --seed 7 --out " + base.string());
  ASSERT_EQ(b.status, 0) << b.err;
  const auto k = nlohmann::json::parse(slurp(base));
  EXPECT_TRUE(k["settings"]["reference"].is_null());
  for (const auto& sample : k["timeline"]) {
    EXPECT_EQ(sample["cost"].is_object(), sample["solved"].get<bool>());
    EXPECT_EQ(sample["g_score"].is_number(), sample["solved"].get<bool>());
  }
  EXPECT_DOUBLE_EQ(k["timeline"].back()["cost"]["awareness"].get<double>(),
                   k["shortening"]["raw_cost"]["awareness"].get<double>());
  fs::remove(base);
}

// Both arms (scenarios/both_arms.yaml): one plan of all 14 joints, from the start to the
// goal of both arms, scored at both grippers; the command that rescores a plan agrees.
TEST(CliPlan, BothArmsPlanMovesAllFourteenJointsFromStartToGoal) {
  const std::string both = sourcePath("scenarios/both_arms.yaml");
  const Scenario sc = loadScenario(both);
  const JointGroup& group = *sc.scene.group;
  ASSERT_EQ(group.dof(), 14u);
  const fs::path out = tempFile("both-arms.json");
  const auto r = run("plan " + both + " --threads 1 --iterations 400 --time 60 --seed 1 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out));
  ASSERT_TRUE(j["solved"].get<bool>());
  EXPECT_EQ(j["joint_names"].get<std::vector<std::string>>(), group.jointNames());
  int right = 0, left = 0;
  for (const auto& n : group.jointNames()) {
    right += n.rfind("right_", 0) == 0;
    left += n.rfind("left_", 0) == 0;
  }
  EXPECT_EQ(right, 7);
  EXPECT_EQ(left, 7);
  EXPECT_EQ(j["tips"], nlohmann::json({"right_gripper", "left_gripper"}));
  const auto& path = j["path"];
  ASSERT_GE(path.size(), 2u);
  for (const auto& q : path) ASSERT_EQ(q.size(), 14u);
  for (std::size_t i = 0; i < 14; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    EXPECT_NEAR(path.front()[i].get<double>(), sc.start[e], 1e-9) << group.jointNames()[i];
    EXPECT_NEAR(path.back()[i].get<double>(), sc.goal.joints[e], 1e-9) << group.jointNames()[i];
    ASSERT_GT(std::abs(sc.goal.joints[e] - sc.start[e]), 0.1) << "the scenario moves every joint";
  }
  // The profile follows both grippers: its travel is at least each one's straight distance.
  GroupKinematics fk(*sc.scene.robot, group, sc.reference);
  double straight = 0.0;
  for (const int tip : group.tipLinkIndices()) {
    fk.setConfiguration(sc.start);
    const Eigen::Vector3d a = fk.rootTLink(tip).translation();
    fk.setConfiguration(sc.goal.joints);
    straight = std::max(straight, (fk.rootTLink(tip).translation() - a).norm());
  }
  EXPECT_GE(j["profile"].back()["s"].get<double>(), straight);

  const auto c = run("cost " + both + " --path " + out.string());
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["tips"], nlohmann::json({"right_gripper", "left_gripper"}));
  const auto recomputed = nlohmann::json::parse(c.out)["cost"];
  for (const char* key : {"weighted_clearance", "awareness"}) {
    EXPECT_DOUBLE_EQ(recomputed[key].get<double>(), j["cost"][key].get<double>()) << key;
  }
  fs::remove(out);
}

TEST(CliPlan, EveryBaselineWritesAScoredPlan) {
  const std::string cluttered = sourcePath("scenarios/cluttered.yaml");
  for (const char* planner : {"rrtconnect", "bitstar"}) {
    const fs::path out = tempFile(std::string(planner) + ".json");
    // RRTConnect on a finer sphere model: the option reaches the planner's engine and the file says so.
    const bool finer = std::string(planner) == "rrtconnect";
    const auto r = run(std::string("plan ") + cluttered + " --planner " + planner + " --time 2" +
                       (finer ? " --sphere-tolerance 0.005 --exact-below 0.01" : "") + " --out " + out.string());
    ASSERT_EQ(r.status, 0) << planner << ": " << r.err;
    const auto j = nlohmann::json::parse(slurp(out));
    EXPECT_EQ(j["planner"], planner);
    EXPECT_DOUBLE_EQ(j["settings"]["sphere_tolerance"].get<double>(), finer ? 0.005 : 0.01);
    EXPECT_DOUBLE_EQ(j["settings"]["exact_below"].get<double>(), finer ? 0.01 : 0.0);
    EXPECT_FALSE(j["settings"].contains("features"));
    // Scored: the pair nearest to the path named. Its clearance may be 0: a baseline's
    // validator proves segments free without keeping epsilon / 2 away (Eq. 12's floor).
    EXPECT_GE(j["cost"]["weighted_clearance"].get<double>(), 0.0);
    EXPECT_FALSE(j["cost"]["obstacle"].get<std::string>().empty());
    fs::remove(out);
  }
}

TEST(CliPlan, NoSolutionInTimeExitsWith3AndSaysSo) {
  // One iteration cannot cross the wall of the cluttered scenario (fixed seed, one thread).
  const fs::path out = tempFile("unsolved.json");
  const auto r = run("plan " + sourcePath("scenarios/cluttered.yaml") + " --threads 1 --iterations 1 --seed 1 --out " +
                     out.string());
  EXPECT_EQ(r.status, 3) << r.err;
  const auto j = nlohmann::json::parse(slurp(out));
  EXPECT_FALSE(j["solved"].get<bool>());
  EXPECT_TRUE(j["path"].empty());
  EXPECT_TRUE(j["cost"].is_null());
  EXPECT_TRUE(j["first_solution_time"].is_null());
  fs::remove(out);
}

// --shorten (issue 14): PLAN.json's path is the shortened one, which simulate executes, and
// the planner's own path and cost stay beside it; --no-shorten leaves the planner's path.
TEST(CliPlan, ShortenKeepsThePlannersPathBesideTheShortenedOne) {
  const std::string detour = sourcePath("scenarios/detour.yaml");
  const fs::path out = tempFile("short.json");
  const std::string args = "plan " + detour + " --threads 1 --iterations 200 --time 60 --seed 5 --out " + out.string();
  ASSERT_EQ(run(args + " --shorten --shorten-attempts 100").status, 0);
  const auto j = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["executes"], "shortened path");
  EXPECT_EQ(j["settings"]["shortening"], "safe");
  EXPECT_EQ(j["shortening"]["by"], "safe");
  EXPECT_EQ(j["settings"]["shorten_attempts"], 100);
  const auto& sh = j["shortening"];
  ASSERT_TRUE(sh.is_object());
  EXPECT_LE(sh["attempts"].get<int>(), 100);
  EXPECT_LT(j["path_length"].get<double>(), sh["raw_path_length"].get<double>());
  EXPECT_GE(j["cost"]["weighted_clearance"].get<double>(), sh["raw_cost"]["weighted_clearance"].get<double>());
  EXPECT_LE(j["cost"]["awareness"].get<double>(), sh["raw_cost"]["awareness"].get<double>());
  ASSERT_EQ(run(args + " --no-shorten").status, 0);
  const auto k = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(k["executes"], "planner's path");
  EXPECT_TRUE(k["shortening"].is_null());
  EXPECT_EQ(k["path"], sh["raw_path"]) << "the same seed and iterations: the planner's path is the same";
  expectBadInput(args + " --shorten --shorten-attempts 0", "--shorten-attempts", "from 1 to 1e+06");
  // On by default; OMPL's simplifyMax as the baseline the issue compares with.
  ASSERT_EQ(run(args).status, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(out))["shortening"]["by"], "safe");
  ASSERT_EQ(run(args + " --shortening ompl-simplify-max").status, 0);
  const auto m = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(m["settings"]["shortening"], "ompl-simplify-max");
  EXPECT_EQ(m["shortening"]["raw_path"], sh["raw_path"]);
  EXPECT_LT(m["path_length"].get<double>(), sh["raw_path_length"].get<double>());
  expectBadInput(args + " --shortening simplify", "--shortening", "simplify");
  expectBadInput(args + " --no-shorten --shortening safe", "--shortening", "excludes");
  fs::remove(out);
}

TEST(CliPlan, BadInputExitsWith2NamingTheOption) {
  const std::string balloons = sourcePath("scenarios/balloons.yaml");
  const std::string out = tempFile("bad.json").string();
  expectBadInput("plan " + balloons + " --alpha 0.7,0.4 --out " + out, "--alpha", "sum to 1");
  expectBadInput("plan " + balloons + " --alpha x --out " + out, "--alpha", "expected two weights");
  expectBadInput("plan " + balloons + " --disable rejection,warp --out " + out, "--disable", "unknown feature 'warp'");
  expectBadInput("plan " + balloons + " --reference 0.05 --out " + out, "--reference", "expected a weighted clearance");
  expectBadInput("plan " + balloons + " --reference 0.05,x --out " + out, "--reference", "expected a weighted clearance");
  expectBadInput("plan " + balloons + " --reference 0.05,-1 --out " + out, "--reference", "deviation >= 0");
  expectBadInput("plan " + balloons + " --time -1 --out " + out, "--time", "positive");
  // A budget ends a run: infinity and 1e300 made plan run until killed.
  expectBadInput("plan " + balloons + " --time inf --out " + out, "--time", "at most 1e+06");
  expectBadInput("plan " + balloons + " --time 1e300 --out " + out, "--time", "at most 1e+06");
  expectBadInput("plan " + balloons + " --range 0 --out " + out, "--range", "at least 0.001");
  expectBadInput("plan " + balloons + " --sphere-tolerance 0 --out " + out, "--sphere-tolerance", "from 0.001 to 0.05 m");
  expectBadInput("plan " + balloons + " --exact-below 0.2 --out " + out, "--exact-below", "from 0 (spheres only) to 0.05 m");
  expectBadInput("plan /nonexistent.yaml --out " + out, "/nonexistent.yaml", "cannot open");
  expectBadInput("plan " + balloons + " --iterations 5 --threads 1 --out /nonexistent/dir/plan.json",
                 "/nonexistent/dir/plan.json", "cannot write");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run("plan " + balloons + " --planner prm --out " + out).status, 2);
}

// Issue 10's bug: a start 0-1 cm from an obstacle loads (exact model) but the planners'
// sphere model sees it in contact; plan must say so at once, exit 2, and write nothing.
TEST(CliPlan, StartWithinTheSphereToleranceExitsWith2NamingStart) {
  const std::string start =
      "right_s0=0.187764,right_s1=-0.974003,right_e0=0.799217,right_e1=2.16558,right_w0=-2.17295,right_w1=0.749765,"
      "right_w2=-1.38327";
  const fs::path scenario = tempFile("start-near.yaml");
  {
    std::ofstream f(scenario);
    f << "robot: {urdf: " << baxterUrdf() << ", base: base, tips: [right_gripper]}\n"
      << "start: {right_s0: 0.187764, right_s1: -0.974003, right_e0: 0.799217, right_e1: 2.16558, right_w0: -2.17295, "
         "right_w1: 0.749765, right_w2: -1.38327}\n"
      << "goal: {joints: {right_s0: -0.482604, right_s1: 0.110577, right_e0: 2.32471, right_e1: 0.0406302, "
         "right_w0: -1.06678, right_w1: 0.868917, right_w2: 0.74015}}\n"
      << "obstacles:\n  - {name: ball, category: object, shape: sphere, radius: 0.03, position: [0.121067, -0.297853, "
         "0.567238]}\n";
  }
  // The precondition, by the tool itself: free by the exact model, within the tolerance.
  const auto exact = run("distance " + scenario.string() + " --model exact --q " + start);
  ASSERT_EQ(exact.status, 0) << exact.err;
  const double d = nlohmann::json::parse(exact.out)["min_distance"].get<double>();
  ASSERT_GT(d, 0.0);
  ASSERT_LT(d, 0.01);
  const auto spheres = run("distance " + scenario.string() + " --model spheres --q " + start);
  ASSERT_EQ(spheres.status, 0) << spheres.err;
  ASSERT_TRUE(nlohmann::json::parse(spheres.out)["in_collision"].get<bool>());

  const fs::path out = tempFile("start-near-plan.json");
  expectBadInput("plan " + scenario.string() + " --iterations 50 --threads 1 --out " + out.string(),
                 scenario.string() + ":2: start:", "tolerance, 0.01 m");
  EXPECT_FALSE(fs::exists(out));
  fs::remove(scenario);
}

}  // namespace
}  // namespace safeplan::test
