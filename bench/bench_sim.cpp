// The physics harness's speed (issue 5): the real-time factor of the balloons simulation
// (physics at 1 kHz and measurement at 240 Hz, no frames) and rendering frames per second at
// 640x480 on one core (llvmpipe limited to one thread). Targets: >= 20x real time, >= 15 fps.
// The plan is the straight joint-space line from the scenario's start to its goal: it passes
// 6.7 cm from the far balloon without touching it, so the run has the measurement's usual
// near-obstacle work and no contact.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/renderer.hpp"
#include "safeplan/sim/simulation.hpp"

namespace {

using namespace safeplan;
using namespace safeplan::sim;

const char* const kSimExact = "BM_BalloonsSimulation/exact";
const char* const kSimSpheres = "BM_BalloonsSimulation/spheres";
const char* const kRender = "BM_RenderFrame/640x480";
const char* const kRenderPng = "BM_RenderFrameAndWritePng/640x480";

const Scenario& scenario() {
  static const Scenario s = loadScenario(std::string(SAFEPLAN_SOURCE_DIR) + "/scenarios/balloons.yaml");
  return s;
}

PlanPath straightPlan() {
  PlanPath p;
  p.source = "bench";
  p.path = {scenario().start, scenario().goal.joints};
  return p;
}

double g_simulated_seconds = 0.0;  // one simulation's length

void BM_Simulation(benchmark::State& state, DistanceModel model) {
  SimulationOptions options;
  options.distance_model = model;
  for (auto _ : state) {
    // Setting up (the Bullet world, the distance engine's sphere covering) is not timed: the
    // figure is the real-time factor of running physics and measurement.
    state.PauseTiming();
    auto sim = std::make_unique<Simulation>(scenario(), straightPlan(), options);
    state.ResumeTiming();
    sim->run();
    g_simulated_seconds = sim->time();
    benchmark::DoNotOptimize(sim->steps().back().measurement.weighted.distance);
    state.PauseTiming();
    sim.reset();
    state.ResumeTiming();
  }
}

void BM_Render(benchmark::State& state, bool write_png) {
  PhysicsWorld world(scenario());
  Renderer renderer(640, 480);
  SceneView view = viewOf(world);
  view.paths = plannedPaths(scenario(), straightPlan().path);
  const std::string png = "/tmp/safeplan-bench-frame.png";
  for (auto _ : state) {
    const Image& img = renderer.render(view);
    if (write_png) writePng(png, img);
    benchmark::DoNotOptimize(img.rgba.data());
  }
  if (write_png) std::remove(png.c_str());
}

// Prints the figures of the targets at the end of the run.
class FigureReporter : public benchmark::ConsoleReporter {
 public:
  using benchmark::ConsoleReporter::ConsoleReporter;
  void ReportRuns(const std::vector<Run>& reports) override {
    ConsoleReporter::ReportRuns(reports);
    for (const Run& run : reports) {
      if (run.error_occurred || run.run_type != Run::RT_Iteration || run.iterations <= 0) continue;
      auto& [sum, count] = seconds_[run.run_name.function_name];
      sum += run.real_accumulated_time / static_cast<double>(run.iterations);
      ++count;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::ostream& out = GetOutputStream();
    char line[160];
    out << "\nsummary (this run, real time, mean over repetitions):\n";
    for (const char* name : {kSimExact, kSimSpheres}) {
      const double s = mean(name);
      if (s <= 0) continue;
      std::snprintf(line, sizeof line, "  real-time factor, %s: %.1fx (%.3f s simulated in %.1f ms; target >= 20x)\n", name,
                    g_simulated_seconds / s, g_simulated_seconds, s * 1e3);
      out << line;
    }
    for (const char* name : {kRender, kRenderPng}) {
      const double s = mean(name);
      if (s <= 0) continue;
      std::snprintf(line, sizeof line, "  %s: %.1f fps (%.2f ms a frame; target >= 15 fps)\n", name, 1.0 / s, s * 1e3);
      out << line;
    }
    out << "  llvmpipe threads (LP_NUM_THREADS): " << (std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "unset")
        << "\n";
    out.flush();
  }

 private:
  double mean(const std::string& name) const {
    const auto it = seconds_.find(name);
    return it == seconds_.end() || it->second.second == 0 ? 0.0 : it->second.first / it->second.second;
  }
  std::map<std::string, std::pair<double, int>> seconds_;
};

}  // namespace

int main(int argc, char** argv) {
  // One core: llvmpipe would otherwise rasterize with a thread per core.
  setenv("LP_NUM_THREADS", "1", 0);
  benchmark::RegisterBenchmark(kSimExact, BM_Simulation, DistanceModel::Exact)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(kSimSpheres, BM_Simulation, DistanceModel::Spheres)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(kRender, BM_Render, false)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(kRenderPng, BM_Render, true)->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  scenario();  // read the scenario before any timing
  FigureReporter reporter(benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
