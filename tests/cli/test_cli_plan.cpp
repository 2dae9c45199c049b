// safeplan plan end to end: PLAN.json with every field, its cost equal to what `safeplan
// cost` recomputes, exit status 3 when unsolved, 2 on bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "cli_support.hpp"
#include "test_support.hpp"

namespace safeplan::test {
namespace {

namespace fs = std::filesystem;

fs::path tempFile(const std::string& name) {
  return fs::temp_directory_path() / ("safeplan-plan-" + std::to_string(::getpid()) + "-" + name);
}

TEST(CliPlan, WritesPlanJsonWhoseCostSafeplanCostRecomputes) {
  const std::string balloons = sourcePath("scenarios/balloons.yaml");
  const fs::path out = tempFile("plan.json");
  const auto r = run("plan " + balloons + " --threads 1 --iterations 120 --time 60 --seed 5 --alpha 0.6,0.4 --out " +
                     out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["scenario"], balloons);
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
  const auto c = run("cost " + balloons + " --path " + out.string());
  ASSERT_EQ(c.status, 0) << c.err;
  const auto recomputed = nlohmann::json::parse(c.out)["cost"];
  for (const char* key : {"clearance", "weighted_clearance", "weighted_clearance_layer2", "awareness", "awareness_layer2",
                          "weight"}) {
    EXPECT_DOUBLE_EQ(recomputed[key].get<double>(), cost[key].get<double>()) << key;
  }
  EXPECT_EQ(recomputed["obstacle"], cost["obstacle"]);
  fs::remove(out);
}

TEST(CliPlan, EveryBaselineWritesAScoredPlan) {
  const std::string cluttered = sourcePath("scenarios/cluttered.yaml");
  for (const char* planner : {"rrtconnect", "bitstar"}) {
    const fs::path out = tempFile(std::string(planner) + ".json");
    const auto r = run(std::string("plan ") + cluttered + " --planner " + planner + " --time 2 --out " + out.string());
    ASSERT_EQ(r.status, 0) << planner << ": " << r.err;
    const auto j = nlohmann::json::parse(slurp(out));
    EXPECT_EQ(j["planner"], planner);
    EXPECT_FALSE(j["settings"].contains("features"));
    EXPECT_GT(j["cost"]["weighted_clearance"].get<double>(), 0.0);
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

TEST(CliPlan, BadInputExitsWith2NamingTheOption) {
  const std::string balloons = sourcePath("scenarios/balloons.yaml");
  const std::string out = tempFile("bad.json").string();
  expectBadInput("plan " + balloons + " --alpha 0.7,0.4 --out " + out, "--alpha", "sum to 1");
  expectBadInput("plan " + balloons + " --alpha x --out " + out, "--alpha", "expected two weights");
  expectBadInput("plan " + balloons + " --disable rejection,warp --out " + out, "--disable", "unknown feature 'warp'");
  expectBadInput("plan " + balloons + " --time -1 --out " + out, "--time", "positive");
  expectBadInput("plan " + balloons + " --range 0 --out " + out, "--range", "positive");
  expectBadInput("plan /nonexistent.yaml --out " + out, "/nonexistent.yaml", "cannot open");
  expectBadInput("plan " + balloons + " --iterations 5 --threads 1 --out /nonexistent/dir/plan.json",
                 "/nonexistent/dir/plan.json", "cannot write");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run("plan " + balloons + " --planner prm --out " + out).status, 2);
}

}  // namespace
}  // namespace safeplan::test
