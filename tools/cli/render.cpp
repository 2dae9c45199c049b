// safeplan render SCENARIO [--plan PLAN.json] [--t T] --out FRAME.png: one frame of the
// simulated scene (issue 5), off-screen with OSMesa. The scene is simulated up to T (the plan
// executed, the people on their timelines, the balloons as the arm left them); without a plan
// the robot holds the scenario's start. The simulation and the frame are the library's
// (sim/still_frame.hpp); this only reads the options.
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/ompl/plan_file.hpp"
#include "safeplan/base/json.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/frame_recorder.hpp"
#include "safeplan/sim/still_frame.hpp"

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
  cmd->add_option("--t", a->t, "simulated time of the frame [s] (default 0)")->check(finiteWithin(0, 3600));
  cmd->add_option("--size", a->size, "image size WxH in pixels (default 640x480)");
  cmd->add_flag("--clearance-colours", a->clearance_colours, "colour the robot by its current weighted clearance");
  cmd->add_option("--out", a->out, "FRAME.png to write (through a temporary file and a rename)")->required();
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    checkOutputFile(a->out, "--out", false);  // before any work (issue 13, item 14)
    const auto [width, height] = sim::parseImageSize(a->size, "--size");
    const Scenario scenario = loadScenario(a->scenario);
    std::optional<PlanPath> plan;
    if (!a->plan.empty()) plan = readPlanFile(a->plan, *scenario.scene.group);
    const double t = sim::renderStill(scenario, plan, sim::StillOptions{a->t, width, height, a->clearance_colours}, a->out);
    std::cout << jsonText(json{{"out", a->out}, {"t", t}, {"size", {width, height}}}) << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
