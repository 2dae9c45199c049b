// Google Benchmark programs for issue 15 (checking at VAMP's pace), on the balloons scenario
// (scenarios/balloons.yaml, its people included) for the right arm and for both arms as one
// 14-joint group with the left arm held (the same scene, the left arm's start and goal both
// at both_arms.yaml's left start):
//  - BM_FreeState/*:     one collision-free state: self-collision alone, and the whole
//                        validity check a planner makes (joint limits, obstacles, self);
//  - BM_FreeStates4/*:   the same states four per call, in the SIMD lanes;
//  - BM_EngineSetup/*:   a distance engine's construction, and with its first self query
//                        (which makes the self-pair tables);
//  - BM_FirstSolution/*: time to the first solution, RRTConnect and BiRRTStar (one thread),
//                        seeds 1-30 in this one process; the counters are the planner's own
//                        first-solution times (median and mean over the seeds, milliseconds).
// The segment pieces of a right-arm planner step (Eq. 4) are in bench_planner.
//
//   bench_checking [--benchmark_filter=FreeState] [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "safeplan/base/input_file.hpp"
#include "safeplan/ompl/planning.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace {

using namespace safeplan;

const char* const kBalloons = SAFEPLAN_SOURCE_DIR "/scenarios/balloons.yaml";

// balloons.yaml with both arms in the group: the left arm's joints at both_arms.yaml's left
// start in both the start and the goal (held), the right arm's as balloons.yaml has them.
std::string bothArmsText() {
  std::string text = readInputFile(kBalloons, "the balloons scenario");
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("bench_checking: balloons.yaml has no '" + from + "'");
    text.replace(at, from.size(), to);
  };
  const std::string left = ",\n        left_s0: -0.352109, left_s1: -1.02755, left_e0: 0.523041, left_e1: 1.20923,"
                           " left_w0: 0.326688, left_w1: 0.873265, left_w2: -2.46786";
  replace("tips: [right_gripper]", "tips: [right_gripper, left_gripper]");
  replace("right_w2: 1.47116}", "right_w2: 1.47116" + left + "}");
  replace("right_w2: -2.37745}", "right_w2: -2.37745" + left + "}");
  return text;
}

struct Arms {
  Scenario scenario;
  std::shared_ptr<SafetyModel> model;
  std::vector<Eigen::VectorXd> free_states;  // uniformly drawn within the limits, valid

  explicit Arms(Scenario s) : scenario(std::move(s)), model(makeSafetyModel(scenario, 0.7)) {
    std::mt19937_64 rng(0x5afe0015ULL);
    const JointGroup& g = model->group();
    auto ws = model->evaluator().makeWorkspace();
    while (free_states.size() < 256) {
      Eigen::VectorXd q(static_cast<Eigen::Index>(g.dof()));
      for (Eigen::Index i = 0; i < q.size(); ++i) {
        q[i] = std::uniform_real_distribution<double>(g.lowerLimits()[i], g.upperLimits()[i])(rng);
      }
      if (model->stateValid(q.data(), *ws)) free_states.push_back(q);
    }
  }
};

const Arms& rightArm() {
  static const Arms a(loadScenario(kBalloons));
  return a;
}
const Arms& bothArms() {
  static const Arms a(parseScenario(bothArmsText(), kBalloons));
  return a;
}

enum class Check { SelfCollision, Valid };

void BM_FreeState(benchmark::State& state, const Arms& (*arms)(), Check check) {
  const Arms& a = arms();
  const SafetyModel& m = *a.model;
  auto cost_ws = m.evaluator().makeWorkspace();
  auto distance_ws = m.engine().makeWorkspace();
  std::size_t k = 0, rejected = 0;
  for (auto _ : state) {
    const double* q = a.free_states[k++ % a.free_states.size()].data();
    const bool ok = check == Check::Valid ? m.stateValid(q, *cost_ws) : !m.engine().selfCollision(q, *distance_ws);
    benchmark::DoNotOptimize(ok);
    rejected += ok ? 0 : 1;
  }
  state.counters["self_pairs"] = static_cast<double>(m.engine().selfCollisionPairs().size());
  state.counters["rejected"] = static_cast<double>(rejected);  // 0: every state is free
}

// The same free states four per call (DistanceEngine::selfCollisions() and the batch
// provesObstaclesApart(): the states in the SIMD lanes), against BM_FreeState's one per call
// (the pairs, or the obstacles, in the lanes). The time is per call of four; the counter
// per_state_s is per state.
void BM_FreeStates4(benchmark::State& state, const Arms& (*arms)(), Check check) {
  const Arms& a = arms();
  const SafetyModel& m = *a.model;
  const std::size_t dof = m.group().dof();
  std::vector<double> qs;
  for (const auto& q : a.free_states) qs.insert(qs.end(), q.data(), q.data() + q.size());
  auto distance_ws = m.engine().makeWorkspace();
  constexpr std::size_t kPerCall = DistanceEngine::kStateLanes;
  std::uint8_t verdict[kPerCall];
  std::size_t k = 0, rejected = 0;
  for (auto _ : state) {
    const double* q = qs.data() + (k % a.free_states.size()) * dof;
    k += kPerCall;
    m.engine().selfCollisions(q, kPerCall, *distance_ws, verdict);
    for (std::uint8_t& v : verdict) v = !v;  // free of self contact
    if (check == Check::Valid) {
      std::uint8_t apart[kPerCall];
      m.engine().provesObstaclesApart(q, kPerCall, *distance_ws, apart);
      for (std::size_t i = 0; i < kPerCall; ++i) verdict[i] &= apart[i];
    }
    benchmark::DoNotOptimize(verdict);
    for (std::uint8_t v : verdict) rejected += v ? 0 : 1;
  }
  state.counters["per_state_s"] =
      benchmark::Counter(static_cast<double>(kPerCall), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["rejected"] = static_cast<double>(rejected);  // 0: every state is free
}

// A distance engine's construction alone, and with its first self query, which makes the
// self-pair tables (collision/pair_table.hpp): on the arms' model and group, the scenario's
// exemptions and reference, no obstacles (the self tables do not depend on them).
void BM_EngineSetup(benchmark::State& state, const Arms& (*arms)(), bool first_self_query) {
  const Arms& a = arms();
  const SafetyModel& m = *a.model;
  DistanceEngineOptions options;
  options.reference = a.scenario.reference;
  std::size_t contacts = 0;
  for (auto _ : state) {
    const DistanceEngine engine(m.model(), m.group(), {}, a.scenario.scene.self_collision_exemptions, options);
    if (first_self_query) {
      const auto ws = engine.makeWorkspace();
      contacts += engine.selfCollision(a.free_states.front().data(), *ws) ? 1 : 0;
    }
    benchmark::DoNotOptimize(engine.sphereCount());
  }
  state.counters["contacts"] = static_cast<double>(contacts);  // 0: the state is free
}

void BM_FirstSolution(benchmark::State& state, const Arms& (*arms)(), const char* planner) {
  const Arms& a = arms();
  PlanRequest r;
  r.planner = planner;
  r.time = 5.0;
  r.threads = 1;
  r.shortening = Shortener::None;
  std::uint64_t seed = 0;
  std::vector<double> times;
  std::size_t unsolved = 0;
  for (auto _ : state) {
    r.seed = ++seed;
    if (r.planner == "birrtstar") r.target_clearance = 0.0;  // any solution meets it: stop at the first
    const PlanOutcome out = plan(a.scenario, r);
    if (out.solved) {
      times.push_back(out.first_solution_time);
    } else {
      ++unsolved;
    }
  }
  std::sort(times.begin(), times.end());
  double sum = 0.0;
  for (double t : times) sum += t;
  state.counters["median_ms"] = times.empty() ? 0.0 : 1e3 * times[times.size() / 2];
  state.counters["mean_ms"] = times.empty() ? 0.0 : 1e3 * sum / static_cast<double>(times.size());
  state.counters["unsolved"] = static_cast<double>(unsolved);
}

}  // namespace

BENCHMARK_CAPTURE(BM_FreeState, right_arm_self_collision, rightArm, Check::SelfCollision)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FreeState, both_arms_self_collision, bothArms, Check::SelfCollision)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FreeState, right_arm_valid, rightArm, Check::Valid)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FreeState, both_arms_valid, bothArms, Check::Valid)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FreeStates4, right_arm_self_collision, rightArm, Check::SelfCollision)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FreeStates4, both_arms_self_collision, bothArms, Check::SelfCollision)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FreeStates4, right_arm_self_and_obstacles, rightArm, Check::Valid)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FreeStates4, both_arms_self_and_obstacles, bothArms, Check::Valid)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EngineSetup, right_arm_construction, rightArm, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EngineSetup, right_arm_first_self_query, rightArm, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EngineSetup, both_arms_construction, bothArms, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EngineSetup, both_arms_first_self_query, bothArms, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FirstSolution, right_arm_rrtconnect, rightArm, "rrtconnect")->Unit(benchmark::kMillisecond)->Iterations(30);
BENCHMARK_CAPTURE(BM_FirstSolution, right_arm_birrtstar, rightArm, "birrtstar")->Unit(benchmark::kMillisecond)->Iterations(30);
BENCHMARK_CAPTURE(BM_FirstSolution, both_arms_rrtconnect, bothArms, "rrtconnect")->Unit(benchmark::kMillisecond)->Iterations(30);
BENCHMARK_CAPTURE(BM_FirstSolution, both_arms_birrtstar, bothArms, "birrtstar")->Unit(benchmark::kMillisecond)->Iterations(30);
