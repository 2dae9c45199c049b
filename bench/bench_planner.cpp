// Google Benchmark programs for what one planner step costs on the balloons scenario
// (scenarios/balloons.yaml, its people included): the pieces of a segment's cost (Eq. 4) for
// 0.4 rad steering steps (the planners' default range until issue 15, kept so that every
// recorded run compares) with free ends, against the motion check OMPL's planners make with
// the same validator; the same for 2 rad steps (*_2rad, the default range since); and the
// cost of one state (Eq. 3). segment_obstacle_free and validity_motion_check are the validity-only
// checks (issue 15): what ClearanceMotionValidator asks, no clearance value.
//
//   bench_planner [--benchmark_min_time=1] [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "safeplan/ompl/planning.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace {

using namespace safeplan;

struct Setup {
  Scenario scenario = loadScenario(SAFEPLAN_SOURCE_DIR "/scenarios/balloons.yaml");
  std::shared_ptr<SafetyModel> model = makeSafetyModel(scenario, 0.7);
  std::vector<Eigen::VectorXd> from, to;

  explicit Setup(double step) {
    std::mt19937_64 rng(0x5afe0004ULL);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const JointGroup& g = model->group();
    auto ws = model->evaluator().makeWorkspace();
    while (from.size() < 128) {
      Eigen::VectorXd qa(static_cast<Eigen::Index>(g.dof())), dir(qa.size());
      for (Eigen::Index i = 0; i < qa.size(); ++i) {
        qa[i] = std::uniform_real_distribution<double>(g.lowerLimits()[i], g.upperLimits()[i])(rng);
        dir[i] = gauss(rng);
      }
      const Eigen::VectorXd qb = (qa + step * dir.normalized()).cwiseMax(g.lowerLimits()).cwiseMin(g.upperLimits());
      if (model->stateValid(qa.data(), *ws) && model->stateValid(qb.data(), *ws)) {
        from.push_back(qa);
        to.push_back(qb);
      }
    }
  }
};

const Setup& setup() {
  static const Setup s(0.4);
  return s;
}
const Setup& longSetup() {
  static const Setup s(2.0);
  return s;
}

enum class Part { SegmentCost, Clearance, SelfCollision, Awareness, StateCost, MotionCheck, ObstacleFree, ValidityCheck };

void BM_Step(benchmark::State& state, Part part, const Setup& (*segments)() = setup) {
  const Setup& s = segments();
  const SafetyModel& m = *s.model;
  auto cost_ws = m.evaluator().makeWorkspace();
  auto clearance_ws = m.clearance().makeWorkspace();
  GroupKinematics fk(m.model(), m.group(), s.scenario.reference);
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ % s.from.size();
    const double* a = s.from[i].data();
    const double* b = s.to[i].data();
    switch (part) {
      case Part::SegmentCost: benchmark::DoNotOptimize(m.evaluator().segmentCost(a, b, *cost_ws).valid); break;
      case Part::Clearance: benchmark::DoNotOptimize(m.clearance().evaluate(a, b, *clearance_ws).weighted_clearance); break;
      case Part::SelfCollision: benchmark::DoNotOptimize(m.clearance().selfCollisionFree(a, b, *clearance_ws)); break;
      case Part::Awareness: benchmark::DoNotOptimize(m.awareness().segment(a, b, fk)); break;
      case Part::StateCost: benchmark::DoNotOptimize(m.evaluator().stateCost(b, *cost_ws).clearance.layer1); break;
      case Part::ObstacleFree: benchmark::DoNotOptimize(m.clearance().obstacleFree(a, b, *clearance_ws)); break;
      case Part::ValidityCheck: {  // what ClearanceMotionValidator::checkMotion() asks (issue 15)
        const bool ok = m.clearance().obstacleFree(a, b, *clearance_ws) && m.clearance().selfCollisionFree(a, b, *clearance_ws);
        benchmark::DoNotOptimize(ok);
        break;
      }
      case Part::MotionCheck: {
        const bool ok = !m.clearance().evaluate(a, b, *clearance_ws).collision && m.clearance().selfCollisionFree(a, b, *clearance_ws);
        benchmark::DoNotOptimize(ok);
        break;
      }
    }
  }
  if (part == Part::Clearance) {  // what the time buys: Eq. 12's lower bound, over the segments
    double sum = 0.0;
    for (std::size_t i = 0; i < s.from.size(); ++i) sum += m.clearance().evaluate(s.from[i].data(), s.to[i].data(), *clearance_ws).clearance;
    state.counters["mean_clearance_mm"] = 1e3 * sum / static_cast<double>(s.from.size());
  }
}

// Time to the first solution on the balloons scenario, one seed per benchmark iteration:
// BiRRTStar (one thread) against RRTConnect, with the same validator and steering range.
// "first_solution_s" is the mean over the iterations of the planner's own first-solution time;
// both stop at their first solution (RRTConnect always does, BiRRTStar by a cost target).
void BM_FirstSolution(benchmark::State& state, const char* planner) {
  const Setup& s = setup();
  PlanRequest r;
  r.planner = planner;
  r.time = 5.0;
  r.threads = 1;
  std::uint64_t seed = 0;
  double total = 0.0;
  for (auto _ : state) {
    r.seed = ++seed;
    if (r.planner == "birrtstar") r.target_clearance = 0.0;  // any solution meets it: stop at the first
    const PlanOutcome out = plan(s.scenario, r);
    total += out.first_solution_time;
    benchmark::DoNotOptimize(out.solved);
  }
  state.counters["first_solution_s"] = total / static_cast<double>(std::max<std::uint64_t>(seed, 1));
}

}  // namespace

BENCHMARK_CAPTURE(BM_FirstSolution, birrtstar, "birrtstar")->Unit(benchmark::kMillisecond)->Iterations(30);
BENCHMARK_CAPTURE(BM_FirstSolution, rrtconnect, "rrtconnect")->Unit(benchmark::kMillisecond)->Iterations(30);
BENCHMARK_CAPTURE(BM_Step, segment_cost, Part::SegmentCost)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, segment_clearance, Part::Clearance)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, segment_self_collision, Part::SelfCollision)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, segment_awareness, Part::Awareness)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, state_cost, Part::StateCost)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, ompl_motion_check, Part::MotionCheck)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, segment_obstacle_free, Part::ObstacleFree)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, validity_motion_check, Part::ValidityCheck)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, segment_cost_2rad, Part::SegmentCost, longSetup)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, segment_clearance_2rad, Part::Clearance, longSetup)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, segment_self_collision_2rad, Part::SelfCollision, longSetup)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, validity_motion_check_2rad, Part::ValidityCheck, longSetup)->Unit(benchmark::kMicrosecond);
