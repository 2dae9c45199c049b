// The batch file's run numbering and per-run variations (issue 11, batch/README.md).
#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include <yaml-cpp/yaml.h>

#include "batch_support.hpp"
#include "safeplan/batch/batch_file.hpp"
#include "safeplan/batch/variation.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace safeplan::test {
namespace {

TEST(BatchFile, RunNumbersCoverEverySampleScenarioAndConfigurationOnceWithConfigurationsFastest) {
  TempDir dir("keys");
  const batch::BatchSpec b = batch::loadBatchFile(writeBatch(dir, "keys", 4));
  ASSERT_EQ(b.totalRuns(), 8u);
  std::set<std::tuple<std::size_t, std::size_t, std::size_t>> seen;
  for (std::size_t run = 1; run <= b.totalRuns(); ++run) {
    const batch::RunKey k = b.key(run);
    EXPECT_EQ(k.run, run);
    EXPECT_EQ(k.configuration, (run - 1) % 2);
    EXPECT_EQ(k.seed, 5 + k.sample - 1);  // seed: 5
    seen.insert({k.sample, k.scenario, k.configuration});
  }
  EXPECT_EQ(seen.size(), 8u);
  EXPECT_EQ(b.key(3).sample, 2u);
}

TEST(BatchFile, VariationsDependOnTheSampleOnlyStayInTheirRangeAndMoveABalloonWithItsRod) {
  TempDir dir("vary");
  const batch::BatchSpec b = batch::loadBatchFile(writeBatch(
      dir, "vary", 3,
      "  - {obstacle: balloon_near, position: {offset: {uniform: [[-0.03, -0.03, 0], [0.03, 0.03, 0]]}}}\n"));
  const Scenario original = loadScenario(balloonsPath());
  const auto obstacle = [](const Scenario& s, const std::string& name) -> Eigen::Vector3d {
    for (const auto& o : s.scene.obstacles) {
      if (o.name == name) return o.root_T_obstacle.translation();
    }
    ADD_FAILURE() << name;
    return Eigen::Vector3d::Zero();
  };
  std::set<std::string> texts;
  for (std::size_t k = 1; k <= 3; ++k) {
    // Both configurations of sample k meet the same draws.
    const batch::VariedScenario a = batch::varyScenario(b, b.key(2 * k - 1));
    const batch::VariedScenario c = batch::varyScenario(b, b.key(2 * k));
    EXPECT_EQ(a.drawn, c.drawn);
    texts.insert(a.drawn.dump());
    const Scenario s = parseScenario(a.yaml, "varied");
    const Eigen::Vector2d feet = a.drawn.at(0).at("feet").get<std::vector<double>>().size() == 2
                                     ? Eigen::Vector2d(a.drawn[0]["feet"][0], a.drawn[0]["feet"][1])
                                     : Eigen::Vector2d::Zero();
    EXPECT_GE(feet.x(), 1.2);
    EXPECT_LE(feet.x(), 1.4);
    EXPECT_GE(feet.y(), -0.7);
    EXPECT_LE(feet.y(), -0.5);
    const Eigen::Vector3d moved = obstacle(s, "balloon_near") - obstacle(original, "balloon_near");
    EXPECT_LE(moved.head<2>().cwiseAbs().maxCoeff(), 0.03);
    EXPECT_GT(moved.norm(), 0.0);
    EXPECT_DOUBLE_EQ(moved.z(), 0.0);
    EXPECT_TRUE((obstacle(s, "rod_near") - obstacle(original, "rod_near")).isApprox(moved, 1e-12));
    EXPECT_TRUE(obstacle(s, "balloon_far").isApprox(obstacle(original, "balloon_far"), 0.0));
    // The run's planner seed is in the file it keeps.
    EXPECT_EQ(s.planner.seed, b.key(2 * k - 1).seed);
  }
  EXPECT_EQ(texts.size(), 3u);  // each sample its own draw
  // The same seed, the same scenario, every time.
  EXPECT_EQ(batch::varyScenario(b, b.key(1)).yaml, batch::varyScenario(b, b.key(1)).yaml);
}

TEST(BatchFile, TheHashChangesWithWhatDecidesTheResultsOnly) {
  TempDir dir("hash");
  const batch::BatchSpec a = batch::loadBatchFile(writeBatch(dir, "h", 2));
  const batch::BatchSpec same = batch::loadBatchFile(writeBatch(dir, "h", 2));
  const batch::BatchSpec more = batch::loadBatchFile(writeBatch(dir, "h", 3));
  EXPECT_EQ(a.hash(), same.hash());
  EXPECT_NE(a.hash(), more.hash());
  // The resolved batch read back is the same batch.
  EXPECT_EQ(batch::batchFromResolved(a.resolved(), "db").hash(), a.hash());
}

// Issue 14's keys: on by default, each switchable per configuration, part of the hash; a
// database made before them replays its runs as they ran (no shortening, rest to rest).
TEST(BatchFile, ShorteningAndTrajectoryArePerConfigurationAndOldDatabasesKeepTheirMeaning) {
  TempDir dir("keys");
  const batch::BatchSpec a = batch::loadBatchFile(writeBatch(dir, "k", 1));
  for (const batch::Configuration& c : a.configurations) {
    EXPECT_EQ(c.shortening, Shortener::SafetyPreserving);
    EXPECT_EQ(c.trajectory, sim::TrajectoryKind::TimeOptimal);
  }
  const std::string path = dir / "off.yaml";
  std::ofstream(path) << "name: k\nscenarios: [" << balloonsPath() << "]\nruns: 1\nbudget: {iterations: 10}\n"
                      << "configurations:\n  - {name: x, shortening: none, trajectory: rest-to-rest}\n"
                      << "  - {name: y, planner: rrtconnect, shortening: ompl-simplify-max}\n";
  const batch::BatchSpec off = batch::loadBatchFile(path);
  EXPECT_EQ(off.configurations[0].shortening, Shortener::None);
  EXPECT_EQ(off.configurations[0].trajectory, sim::TrajectoryKind::RestToRest);
  EXPECT_EQ(off.configurations[1].shortening, Shortener::OmplSimplifyMax);
  EXPECT_EQ(off.configurations[1].trajectory, sim::TrajectoryKind::TimeOptimal);
  const batch::BatchSpec back = batch::batchFromResolved(off.resolved(), "db");
  EXPECT_EQ(back.hash(), off.hash());
  nlohmann::json old = a.resolved();
  for (auto& c : old["configurations"]) {
    c.erase("shortening");
    c.erase("trajectory");
  }
  const batch::BatchSpec before = batch::batchFromResolved(old, "db");
  EXPECT_EQ(before.configurations[0].shortening, Shortener::None);
  EXPECT_EQ(before.configurations[0].trajectory, sim::TrajectoryKind::RestToRest);
  EXPECT_NE(before.hash(), a.hash());
}

}  // namespace
}  // namespace safeplan::test
