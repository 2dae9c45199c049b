// The planners on the shipped scenarios and on random scenes: valid paths under an
// independent dense check, reproducibility, every BiRRTStar feature switchable, a timeline
// that never gets worse, C-Forest sharing.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "planner_support.hpp"
#include "safeplan/ompl/planning.hpp"

namespace safeplan::test {
namespace {

const std::vector<std::string> kScenarios = {"scenarios/balloons.yaml", "scenarios/handover.yaml",
                                             "scenarios/cluttered.yaml"};

// Sanitized builds run the planners several times slower; the time budgets follow.
// They look for memory and threading errors, not for statistics, so they also take fewer of
// the random problems (the plain build runs all 20 and holds the solved counts).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr double kSlowdown = 3.0;
constexpr std::uint64_t kRandomProblems = 5;
#else
constexpr double kSlowdown = 1.0;
constexpr std::uint64_t kRandomProblems = 20;
#endif

// A time budget for the OMPL planners, one thread: 0.25 s (the anytime planners use all of
// it); RRTstar on the clearance objective, which computes every sample's clearance and grows
// a single tree, 1 s.
PlanRequest quick(const std::string& planner) {
  PlanRequest r;
  r.planner = planner;
  r.time = (planner == "rrtstar-clearance" ? 1.0 : 0.25) * kSlowdown;
  r.threads = 1;
  r.seed = 3;
  return r;
}

// Reproducible BiRRTStar runs: one thread and an iteration budget, the time far off.
PlanRequest counted(int iterations) {
  PlanRequest r = quick("birrtstar");
  r.time = 60.0;
  r.iterations = static_cast<std::uint64_t>(iterations);
  return r;
}

// Every planner, every problem: a path, when there is one, is free under the dense check
// and joins the start to a goal configuration. Each planner must solve most problems.
class EveryPlanner : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPlanner, PathsAreValidUnderAnIndependentDenseCheck) {
  const std::string planner = GetParam();
  std::vector<Scenario> problems;
  for (const std::string& s : kScenarios) problems.push_back(loadScenario(sourcePath(s)));
  for (std::uint64_t seed = 1; seed <= kRandomProblems; ++seed) problems.push_back(randomScene(seed));
  int solved = 0;
  std::size_t states = 0;
  // BiRRTStar on an iteration budget: the outcome does not depend on the machine's speed
  // (or a sanitizer's), and 250 iterations include optimisation after the first solution.
  const PlanRequest request = planner == "birrtstar" ? counted(250) : quick(planner);
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const Scenario& sc = problems[i];
    const PlanOutcome r = plan(sc, request);
    if (!r.solved) continue;
    ++solved;
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_TRUE(r.path.front().isApprox(sc.start, 1e-12)) << "problem " << i;
    const auto goals = goalConfigurations(sc, *makeSafetyModel(sc, 0.7), 8, r.settings.seed);
    bool at_goal = false;
    for (const auto& g : goals) at_goal = at_goal || (r.path.back() - g).norm() < 1e-9;
    EXPECT_TRUE(at_goal) << "problem " << i << " ends away from every goal configuration";
    const DenseCheck c = denseCheck(sc, r.path);
    states += c.states;
    EXPECT_TRUE(c.valid) << planner << ", problem " << i << ": " << c.what;
    EXPECT_TRUE(r.cost.valid) << "problem " << i;
  }
  std::printf("%s: solved %d of %zu problems; %zu states checked densely\n", planner.c_str(), solved, problems.size(), states);
  // The bi-directional planners solve nearly all of these problems within the budget
  // (BiRRTStar 22 of 23 in 250 iterations, the same every run); the optimising single-tree
  // baselines may not, but must solve some.
  if (planner == "birrtstar" || planner == "rrtconnect") {
    EXPECT_GE(solved, static_cast<int>(problems.size()) - 2) << planner;
  } else {
    EXPECT_GE(solved, 1) << planner;
  }
}

INSTANTIATE_TEST_SUITE_P(Planners, EveryPlanner, ::testing::ValuesIn(plannerNames()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

TEST(BiRRTStar, OneThreadAFixedSeedAndAnIterationLimitGiveTheSamePath) {
  // detour.yaml: solved well within 150 iterations, and a search long enough to diverge
  // between seeds.
  const Scenario sc = loadScenario(sourcePath("scenarios/detour.yaml"));
  PlanRequest r = counted(150);
  r.seed = 11;
  const PlanOutcome a = plan(sc, r);
  const PlanOutcome b = plan(sc, r);
  ASSERT_TRUE(a.solved);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]) << "waypoint " << i;
  EXPECT_EQ(a.counters, b.counters);
  r.seed = 12;
  const PlanOutcome c = plan(sc, r);
  bool differs = c.path.size() != a.path.size();
  for (std::size_t i = 0; !differs && i < a.path.size(); ++i) differs = c.path[i] != a.path[i];
  EXPECT_TRUE(differs) << "another seed should give another search";
}

// The timeline's best costs: each improvement is preferred over the one before (>_g), so the
// reported best never gets worse.
void expectNeverWorse(const PlanOutcome& r, const CostWeights& w) {
  std::optional<Cost> previous;
  for (const PlanSample& s : r.timeline) {
    ASSERT_TRUE(s.birrt.has_value());
    if (!s.solved) {
      EXPECT_FALSE(previous.has_value()) << "solved, then unsolved at t = " << s.time;
      continue;
    }
    const Cost& c = s.birrt->best;
    if (previous) {
      const bool same = c.clearance.layer1 == previous->clearance.layer1 && c.awareness.layer1 == previous->awareness.layer1 &&
                        c.clearance.layer2 == previous->clearance.layer2 && c.awareness.layer2 == previous->awareness.layer2;
      EXPECT_TRUE(same || preferred(c, *previous, w)) << "the best got worse at t = " << s.time;
    }
    previous = c;
  }
}

class WithoutFeature : public ::testing::TestWithParam<std::string> {};

// detour.yaml, where every feature switched off still solves in 100 iterations (balloons.yaml's
// ring of balloons round the shoulder takes thousands without the anytime search).
TEST_P(WithoutFeature, StillSolvesTheDetourScenarioAndNeverGetsWorse) {
  const Scenario sc = loadScenario(sourcePath("scenarios/detour.yaml"));
  PlanRequest r = counted(100);
  r.disabled = {GetParam()};
  if (GetParam() == "cforest") r.threads = 2;  // off: two independent instances
  const PlanOutcome out = plan(sc, r);
  ASSERT_TRUE(out.solved);
  EXPECT_FALSE(out.settings.features.value(GetParam()));
  EXPECT_TRUE(denseCheck(sc, out.path).valid);
  CostWeights w;
  w.use_layer2 = GetParam() != "layer2";
  expectNeverWorse(out, w);
  if (GetParam() == "rejection") {
    EXPECT_EQ(out.counters.at("rejected"), 0u);
  }
  if (GetParam() == "pruning") {
    EXPECT_EQ(out.counters.at("pruned"), 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Features, WithoutFeature, ::testing::ValuesIn(omplx::BiRRTStarFeatures::names()));

// On detour.yaml, where 300 iterations leave room to improve (balloons.yaml's ring of balloons
// round the shoulder takes about 1,000 to the first solution).
TEST(BiRRTStar, AllFeaturesTimelineNeverGetsWorseAndImproves) {
  const Scenario sc = loadScenario(sourcePath("scenarios/detour.yaml"));
  PlanRequest r = counted(300);
  const PlanOutcome out = plan(sc, r);
  ASSERT_TRUE(out.solved);
  expectNeverWorse(out, CostWeights{});
  // The first solution (RRT-Connect behaviour) is improved on by the optimisation.
  int improvements = 0;
  for (const PlanSample& s : out.timeline) improvements += s.birrt && s.birrt->improvement ? 1 : 0;
  EXPECT_GE(improvements, 2);
  EXPECT_GT(out.counters.at("rewire_tests"), 0u);
}

TEST(BiRRTStar, CForestInstancesShareTheirBestSolutions) {
  const Scenario sc = loadScenario(sourcePath("scenarios/cluttered.yaml"));
  PlanRequest r = quick("birrtstar");
  r.threads = 3;
  r.time = 1.0 * kSlowdown;
  const PlanOutcome out = plan(sc, r);
  ASSERT_TRUE(out.solved);
  EXPECT_EQ(out.settings.threads, 3u);
  EXPECT_GT(out.counters.at("shared_received"), 0u);
  EXPECT_TRUE(denseCheck(sc, out.path).valid);
}

TEST(BiRRTStar, PoseGoalRootsSeveralGoalTrees) {
  const Scenario sc = loadScenario(sourcePath("scenarios/handover.yaml"));
  ASSERT_EQ(sc.goal.kind, GoalSpec::Kind::Pose);
  const auto model = makeSafetyModel(sc, 0.7);
  const PlanRequest request = counted(150);
  // The same seed as plan() will use, so that both find the same solutions.
  const auto goals = goalConfigurations(sc, *model, 8, request.seed.value_or(sc.planner.seed));
  EXPECT_GE(goals.size(), 3u);
  GroupKinematics fk(model->model(), model->group(), sc.reference);
  const auto ws = model->evaluator().makeWorkspace();
  for (const auto& g : goals) {
    EXPECT_TRUE(model->stateValid(g.data(), *ws));
    const auto [position, angle] = poseError(sc.goal.pose, g.data(), fk);
    EXPECT_LE(position, sc.goal.pose.position_tolerance);
    EXPECT_LE(angle, sc.goal.pose.orientation_tolerance);
  }
  const PlanOutcome out = plan(sc, request);
  ASSERT_TRUE(out.solved);
  EXPECT_EQ(out.settings.goal_states, goals.size());
}

// The steering step: the request's, else the scenario's planner.range, else the default; the
// OMPL baselines and BiRRTStar alike, and PLAN.json's settings say which was used.
TEST(Planning, TheSteeringStepIsTheRequestsElseTheScenariosElseTheDefault) {
  Scenario sc = loadScenario(sourcePath("scenarios/balloons.yaml"));  // planner: {range: 2.0}
  PlanRequest r;
  r.planner = "rrtconnect";
  r.iterations = 1;
  r.threads = 1;
  r.shortening = Shortener::None;
  EXPECT_EQ(plan(sc, r).settings.range, 2.0);
  r.planner = "birrtstar";
  EXPECT_EQ(plan(sc, r).settings.range, 2.0);
  sc.planner.range.reset();
  EXPECT_EQ(plan(sc, r).settings.range, omplx::kDefaultRange);
  r.range = 0.35;
  EXPECT_EQ(plan(sc, r).settings.range, 0.35);
  r.range = 0.0;
  EXPECT_THROW(plan(sc, r), std::invalid_argument);
}

TEST(Planning, BadSettingsAreRefusedByName) {
  const Scenario sc = loadScenario(sourcePath("scenarios/balloons.yaml"));
  PlanRequest r;
  r.planner = "prm";
  EXPECT_THROW(plan(sc, r), std::invalid_argument);
  r.planner = "birrtstar";
  r.disabled = {"warp_drive"};
  EXPECT_THROW(plan(sc, r), std::invalid_argument);
  r.disabled.clear();
  r.alpha_clearance = 1.5;
  EXPECT_THROW(plan(sc, r), std::invalid_argument);
}

}  // namespace
}  // namespace safeplan::test
