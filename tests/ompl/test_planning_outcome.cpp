// What plan() reports besides the path, for the batch layer: the planner counters and their
// invariants, the timeline in the bi-objective cost for every planner (best and g-score),
// the cost seen from the goal, the cost profile, CPU time, and the OMPL baselines'
// reproducibility within one process.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "safeplan/ompl/planning.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "test_support.hpp"

namespace safeplan::test {
namespace {

PlanRequest counted(const std::string& planner, std::uint64_t iterations, std::uint64_t seed = 3) {
  PlanRequest r;
  r.planner = planner;
  r.time = 60.0;
  r.iterations = iterations;
  r.threads = 1;
  r.seed = seed;
  return r;
}

const Scenario& balloons() {
  static const Scenario sc = loadScenario(sourcePath("scenarios/balloons.yaml"));
  return sc;
}

const Scenario& detour() {
  static const Scenario sc = loadScenario(sourcePath("scenarios/detour.yaml"));
  return sc;
}

TEST(PlanCounters, FastEstimationSkipsOnlyWhenOn) {
  for (const bool fast : {false, true}) {
    PlanRequest r = counted("birrtstar", 250);
    if (!fast) r.disabled = {"fast_estimation"};
    const PlanOutcome out = plan(detour(), r);
    ASSERT_TRUE(out.solved) << fast;
    const auto& c = out.counters;
    if (fast) {
      EXPECT_GT(c.at("rewire_skipped"), 0u) << "Algorithm 3 spares some exact segment costs on detour";
    } else {
      EXPECT_EQ(c.at("rewire_skipped"), 0u);
    }
    EXPECT_GT(c.at("rewire_tests"), 0u) << fast;
    // Every exact segment cost of choose-parent and rewire is a segment evaluation.
    EXPECT_GE(c.at("segment_evaluations"), c.at("rewire_tests")) << fast;
    // Each state ever inserted (in the trees now, or pruned since), other than the roots, and
    // each rejected one was first a generated state; states in contact or whose segment is
    // blocked are generated but neither.
    const std::uint64_t roots = 1 + out.settings.goal_states;
    EXPECT_GE(c.at("states_generated"), c.at("states") + c.at("pruned") - roots + c.at("rejected")) << fast;
    EXPECT_GT(c.at("states_generated"), c.at("states") + c.at("pruned") - roots) << "some steps end blocked";
  }
}

// g(v, v) of Eq. 2 is alpha_1 + alpha_2 = 1.
TEST(PlanTimeline, BiRRTStarSamplesCarryTheBestCostAndTheGScoreAgainstTheReference) {
  PlanRequest r = counted("birrtstar", 300);
  r.reference = std::make_pair(0.05, 0.6);
  const PlanOutcome out = plan(detour(), r);
  ASSERT_TRUE(out.solved);
  ASSERT_EQ(out.settings.reference, r.reference);
  const Cost reference = Cost::of(0.05, 0.6);
  int solved = 0;
  for (const PlanSample& s : out.timeline) {
    ASSERT_TRUE(s.birrt.has_value());
    EXPECT_EQ(s.best.has_value(), s.solved) << s.time;
    EXPECT_EQ(s.g_score.has_value(), s.solved) << s.time;
    if (!s.solved) continue;
    ++solved;
    EXPECT_EQ(s.best->clearance.layer1, s.birrt->best.clearance.layer1);
    EXPECT_DOUBLE_EQ(*s.g_score, g(*s.best, reference, out.model->weights())) << s.time;
  }
  EXPECT_GT(solved, 0);
  // The samples are the planner's: its own path's cost, before the shortening (which may
  // raise the clearance, as it does here since issue 15's sharper Eq. 10).
  ASSERT_TRUE(out.shortening.has_value());
  EXPECT_DOUBLE_EQ(out.timeline.back().best->clearance.layer1, out.shortening->raw_cost.total.clearance.layer1);
}

class BaselineTimeline : public ::testing::TestWithParam<std::string> {};

// On handover: a pose goal, so several goal states (four IK solutions with seed 4), and
// carol's arm to keep clear of. (cluttered's window takes RRT* more than 1500 iterations
// with the complete gripper; this test is about the timeline, not the solve rate.)
TEST_P(BaselineTimeline, EverySolvedSampleIsScoredAndTheLastIsThePathReturned) {
  static const Scenario handover = loadScenario(sourcePath("scenarios/handover.yaml"));
  const PlanOutcome out = plan(handover, counted(GetParam(), 1500, 4));
  ASSERT_TRUE(out.solved);
  ASSERT_GE(out.timeline.size(), 2u);
  const CostWeights& w = out.model->weights();
  bool first = true;
  std::optional<Cost> first_best;
  for (std::size_t i = 0; i < out.timeline.size(); ++i) {
    const PlanSample& s = out.timeline[i];
    EXPECT_FALSE(s.birrt.has_value());
    if (i > 0) {
      EXPECT_GT(s.time, out.timeline[i - 1].time) << "times unique and increasing";
    }
    EXPECT_EQ(s.best.has_value(), s.solved) << "t = " << s.time;
    EXPECT_EQ(s.g_score.has_value(), s.solved) << "t = " << s.time;
    if (!s.solved) continue;
    // A valid path scored with every segment. A baseline's path may pass within epsilon / 2
    // of an obstacle (its validator proves segments free without an epsilon): clearance 0.
    EXPECT_GE(s.best->clearance.layer1, 0.0);
    EXPECT_TRUE(std::isfinite(s.best->clearance.layer1));
    if (first) {
      EXPECT_DOUBLE_EQ(*s.g_score, 1.0) << "the reference is the first solution's cost";
      first_best = s.best;
      first = false;
    }
  }
  const PlanSample& last = out.timeline.back();
  EXPECT_DOUBLE_EQ(last.time, out.planning_time);
  // The timeline is the planner's: its path, before the shortening that follows it.
  const Cost& returned = out.shortening ? out.shortening->raw_cost.total : out.cost.total;
  EXPECT_EQ(last.best->clearance.layer1, returned.clearance.layer1);
  EXPECT_EQ(last.best->awareness.layer2, returned.awareness.layer2);
  if (GetParam() == "rrtstar" || GetParam() == "bitstar") {
    // The latest reported solution, rebuilt from what the callback gave (RRTstar: without
    // its start and goal, backwards; BITstar: backwards), is the path solve() returns.
    const PlanSample& before = out.timeline[out.timeline.size() - 2];
    ASSERT_TRUE(before.solved);
    EXPECT_DOUBLE_EQ(before.best->clearance.layer1, returned.clearance.layer1);
    EXPECT_DOUBLE_EQ(before.best->awareness.layer1, returned.awareness.layer1);
    EXPECT_DOUBLE_EQ(before.best->clearance.layer2, returned.clearance.layer2);
    EXPECT_DOUBLE_EQ(before.best->awareness.layer2, returned.awareness.layer2);
    EXPECT_DOUBLE_EQ(*before.g_score, g(*before.best, *first_best, w)) << "against the first solution";
  }
}

INSTANTIATE_TEST_SUITE_P(Planners, BaselineTimeline, ::testing::Values("rrtconnect", "rrtstar", "bitstar"));

TEST(PlanOutcome, CostFromTheGoalProfileAndCpuTime) {
  const PlanOutcome out = plan(detour(), counted("birrtstar", 200));
  ASSERT_TRUE(out.solved);
  EXPECT_EQ(out.cost_from_goal.clearance.layer1, out.cost.total.clearance.layer1);
  EXPECT_EQ(out.cost_from_goal.awareness.layer1, out.cost.total.awareness.layer1);
  EXPECT_EQ(out.cost_from_goal.segments, out.cost.total.segments);
  ASSERT_GT(out.profile.size(), out.path.size());
  EXPECT_EQ(out.profile.front().s, 0.0);
  EXPECT_EQ(out.profile.front().weighted_clearance, out.cost.states.front().clearance.layer1);
  EXPECT_EQ(out.profile.back().awareness, out.cost.states.back().awareness.layer1);
  for (std::size_t i = 1; i < out.profile.size(); ++i) {
    EXPECT_LE(out.profile[i].s - out.profile[i - 1].s, detour().awareness.resolution + 1e-12);
  }
  // The path's clearance (Eq. 7, layer 1) is the worst along it, no better than any state's.
  for (const ProfilePoint& p : out.profile) EXPECT_GE(p.weighted_clearance, out.cost.total.clearance.layer1 - 1e-9);
  EXPECT_GT(out.cpu_time, 0.0);
  EXPECT_LE(out.cpu_time, out.planning_time * 2.0 + 0.05) << "one planner thread (and the process's others)";
}

// A batch runs many plans in one process; a plan must not depend on those before it.
class OmplReproducible : public ::testing::TestWithParam<std::string> {};

// Budgets that solve detour.yaml with seeds 7 and 70 (RRTstar on the clearance objective is slow
// per iteration: it tests hundreds of rewirings of each new state).
std::uint64_t reproducibleBudget(const std::string& planner) {
  if (planner == "rrtstar-clearance") return 120;
  if (planner == "bitrrt-clearance") return 3000;  // it stops at its first solution
  return 400;
}

TEST_P(OmplReproducible, TheSameSeedGivesTheSamePathAfterOtherPlans) {
  const std::uint64_t budget = reproducibleBudget(GetParam());
  const PlanRequest r = counted(GetParam(), budget, 7);
  const PlanOutcome a = plan(detour(), r);
  plan(detour(), counted("rrtstar", 100, 8));  // draws from OMPL's generators in between
  plan(detour(), counted(GetParam(), 50, 9));
  const PlanOutcome b = plan(detour(), r);
  ASSERT_TRUE(a.solved) << GetParam();
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]) << "waypoint " << i;
  EXPECT_EQ(a.counters, b.counters);
  const PlanOutcome c = plan(detour(), counted(GetParam(), budget, 70));
  bool differs = c.path.size() != a.path.size();
  for (std::size_t i = 0; !differs && i < a.path.size(); ++i) differs = c.path[i] != a.path[i];
  EXPECT_TRUE(differs) << "another seed should give another search";
}

INSTANTIATE_TEST_SUITE_P(Planners, OmplReproducible,
                         ::testing::Values("rrtconnect", "rrtstar", "rrtstar-clearance", "bitrrt-clearance"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

TEST(PlanSettings, AReferenceMustBeFinite) {
  PlanRequest r = counted("birrtstar", 10);
  r.reference = std::make_pair(std::numeric_limits<double>::infinity(), 0.5);
  EXPECT_THROW(plan(balloons(), r), SettingError);
  r.reference = std::make_pair(0.05, -0.1);
  EXPECT_THROW(plan(balloons(), r), SettingError);
}

// Issue 14's shortening after any planner: the path to execute is shorter and never worse
// on layer 1 of either objective than the planner's own, which is kept as it was (the same
// as planning without shortening, on an iteration budget); the same seed, the same path.
TEST(PlanShortening, ShorterNeverLessSafeDeterministicAndThePlannersPathKept) {
  for (const std::string planner : {"birrtstar", "rrtconnect"}) {
    PlanRequest r = counted(planner, 300, 1);
    r.shortening = Shortener::None;
    const PlanOutcome raw = plan(detour(), r);
    r.shortening = Shortener::SafetyPreserving;
    const PlanOutcome a = plan(detour(), r), b = plan(detour(), r);
    ASSERT_TRUE(raw.solved && a.solved) << planner;
    EXPECT_FALSE(raw.shortening.has_value());
    ASSERT_TRUE(a.shortening.has_value()) << planner;
    const Shortening& sh = *a.shortening;
    EXPECT_EQ(sh.raw_path, raw.path) << planner;
    EXPECT_DOUBLE_EQ(sh.raw_path_length, raw.path_length);
    EXPECT_DOUBLE_EQ(sh.raw_cost.total.clearance.layer1, raw.cost.total.clearance.layer1);
    EXPECT_EQ(a.path.front(), raw.path.front());
    EXPECT_EQ(a.path.back(), raw.path.back());
    EXPECT_LT(a.path_length, raw.path_length) << planner;
    EXPECT_GE(a.cost.total.clearance.layer1, raw.cost.total.clearance.layer1) << planner;
    EXPECT_LE(a.cost.total.awareness.layer1, raw.cost.total.awareness.layer1) << planner;
    EXPECT_LE(sh.attempts, 200u);
    EXPECT_FALSE(sh.clock_ended) << "200 attempts take well under 0.2 x 60 s";
    EXPECT_DOUBLE_EQ(a.settings.shorten_time, kShorteningTimeFraction * 60.0);
    EXPECT_EQ(a.path, b.path) << planner;
    ASSERT_FALSE(a.profile.empty());
    EXPECT_NEAR(a.profile.back().s, b.profile.back().s, 1e-12);
  }
  PlanRequest bad = counted("birrtstar", 10, 1);
  bad.shorten_attempts = 0;
  EXPECT_THROW(plan(detour(), bad), SettingError);
  EXPECT_EQ(PlanRequest{}.shortening, Shortener::SafetyPreserving) << "on by default (issue 14)";
}

// The baseline of issue 14's comparison: OMPL's simplifyMax after the planner keeps the path
// valid and makes it shorter, with the same seed the same path; the planner's path is kept.
TEST(PlanShortening, OmplSimplifyMaxIsTheSeededBaseline) {
  PlanRequest r = counted("rrtconnect", 300, 1);
  r.shortening = Shortener::None;
  const PlanOutcome raw = plan(detour(), r);
  r.shortening = Shortener::OmplSimplifyMax;
  const PlanOutcome a = plan(detour(), r), b = plan(detour(), r);
  ASSERT_TRUE(raw.solved && a.solved);
  ASSERT_TRUE(a.shortening.has_value());
  EXPECT_EQ(a.shortening->by, Shortener::OmplSimplifyMax);
  EXPECT_EQ(a.shortening->raw_path, raw.path);
  EXPECT_TRUE(a.cost.valid);
  EXPECT_LT(a.path_length, raw.path_length);
  EXPECT_EQ(a.path.front(), raw.path.front());
  EXPECT_LT((a.path.back() - raw.path.back()).norm(), 1e-9);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(parseShortener("ompl-simplify-max", "x"), Shortener::OmplSimplifyMax);
  EXPECT_THROW(parseShortener("simplify", "x"), SettingError);
}

}  // namespace
}  // namespace safeplan::test
