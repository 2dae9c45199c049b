// safeplan render SCENARIO [--plan PLAN.json] [--t T] --out FRAME.png: one frame of the
// simulated scene (issue 5), off-screen with OSMesa. The scene is simulated up to T (the plan
// executed, the people on their timelines, the balloons as the arm left them); without a plan
// the robot holds the scenario's start.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/frame_recorder.hpp"
#include "safeplan/ompl/plan_file.hpp"
#include "safeplan/sim/renderer.hpp"
#include "safeplan/sim/simulation.hpp"

namespace safeplan::cli {

Runner addRender(CLI::App& app) {
  struct Args {
    std::string scenario, plan, out, size = "640x480";
    double t = 0.0;
    bool clearance_colours = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("render", "render one frame of the simulated scene as PNG (off-screen)");
  cmd->add_option("scenario", a->scenario, "scenario file (YAML)")->required();
  cmd->add_option("--plan", a->plan, "PLAN.json to execute up to --t (default: hold the start)");
  cmd->add_option("--t", a->t, "simulated time of the frame [s] (default 0)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--size", a->size, "image size WxH in pixels (default 640x480)");
  cmd->add_flag("--clearance-colours", a->clearance_colours, "colour the robot by its current weighted clearance");
  cmd->add_option("--out", a->out, "FRAME.png to write (through a temporary file and a rename)")->required();
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    const auto [width, height] = sim::parseImageSize(a->size, "--size");
    const Scenario scenario = loadScenario(a->scenario);
    PlanPath plan;
    if (a->plan.empty()) {
      plan.source = "the scenario's start";
      plan.path = {scenario.start};
    } else {
      plan = readPlanFile(a->plan, *scenario.scene.group);
    }
    sim::SimulationOptions options;
    options.duration = a->t;
    sim::Simulation simulation(scenario, plan, options);
    simulation.run();
    sim::SceneView view = sim::viewOf(simulation.world());
    if (!a->plan.empty()) view.path = sim::plannedPath(scenario, plan.path);
    if (a->clearance_colours) view.weighted_clearance = simulation.steps().back().measurement.weighted.distance;
    sim::Renderer renderer(width, height);
    sim::writePng(a->out, renderer.render(view));
    std::cout << json{{"out", a->out}, {"t", simulation.time()}, {"size", {width, height}}}.dump() << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
