// safeplan simulate SCENARIO --plan PLAN.json --out SIM.json [--frames DIR] [--fps F]
//   [--size WxH] [--duration S] [--trajectory time-optimal|rest-to-rest] [--max-deviation R]
//   [--blend-margin M]: executes a plan in the Bullet harness (issue 5), writes
// SIM.json (settings, per-step series, summary) whole or not at all, prints the summary.
// The run, its frames and SIM.json are the library's (sim/); this only reads the options.
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/base/json.hpp"
#include "safeplan/ompl/plan_file.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/frame_recorder.hpp"
#include "safeplan/sim/sim_report.hpp"
#include "safeplan/sim/simulation.hpp"

namespace safeplan::cli {

Runner addSimulate(CLI::App& app) {
  struct Args {
    std::string scenario, plan, out, model = "exact", frames, size = "640x480", trajectory = "time-optimal";
    double max_deviation = 0.05, blend_margin = 0.005;
    double duration = -1.0, control_rate = 240.0, physics_rate = 1000.0, velocity_scale = 1.0, threshold = 0.2;
    double fps = 25.0;
    bool clearance_colours = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("simulate", "execute a plan in the Bullet physics harness; writes SIM.json");
  cmd->add_option("scenario", a->scenario, "scenario file (YAML)")->required();
  cmd->add_option("--plan", a->plan, "PLAN.json: {\"joint_names\": [...], \"path\": [[...], ...]}")->required();
  cmd->add_option("--out", a->out, "SIM.json to write (through a temporary file and a rename; '-': standard output)")->required();
  cmd->add_option("--duration", a->duration, "simulated time [s] (default: the scenario's, else the plan's + 0.5 s)")
      ->check(finiteWithin(0, 3600));
  cmd->add_option("--control-rate", a->control_rate, "measurement rate [Hz] (default 240)");
  cmd->add_option("--physics-rate", a->physics_rate, "physics rate [Hz] (default 1000)");
  cmd->add_option("--velocity-scale", a->velocity_scale, "share of the URDF velocity limits, (0, 1] (default 1)");
  cmd->add_option("--threshold", a->threshold, "proximity threshold for the time near people [m] (default 0.2)");
  cmd->add_option("--trajectory", a->trajectory,
                  "time-optimal (along blends checked by the planner's model; default) or rest-to-rest "
                  "(stops at every waypoint)")
      ->check(CLI::IsMember({"time-optimal", "rest-to-rest"}));
  cmd->add_option("--max-deviation", a->max_deviation, "largest blend deviation [rad] (default 0.05)")->check(finiteWithin(0, 1));
  cmd->add_option("--blend-margin", a->blend_margin,
                  "how far the blended curve's weighted clearance may fall below the plan's [m] (default 0.005)")
      ->check(finiteWithin(0, 1));
  cmd->add_option("--frames", a->frames, "folder for PNG frames (and video.mp4 when ffmpeg is present)");
  cmd->add_option("--fps", a->fps, "frame rate [1/s] (default 25)");
  cmd->add_option("--size", a->size, "frame size WxH in pixels (default 640x480)");
  cmd->add_flag("--clearance-colours", a->clearance_colours, "colour the robot by its current weighted clearance");
  addModelOption(cmd, a->model);
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    checkOutputFile(a->out, "--out", true);  // before any work (issue 13, item 14)
    const auto [width, height] = sim::parseImageSize(a->size, "--size");
    const Scenario scenario = loadScenario(a->scenario);
    const PlanPath plan = readPlanFile(a->plan, *scenario.scene.group);
    sim::SimulationOptions options;
    options.duration = a->duration;
    options.control_rate = a->control_rate;
    options.physics.physics_rate = a->physics_rate;
    options.velocity_scale = a->velocity_scale;
    options.proximity_threshold = a->threshold;
    options.distance_model = modelFrom(a->model);
    options.trajectory = {sim::parseTrajectoryKind(a->trajectory, "--trajectory"), a->max_deviation, a->blend_margin};
    sim::Simulation simulation(scenario, plan, options);
    std::optional<sim::FrameRecording> frames;
    std::optional<sim::FrameRecorder> recorder;
    if (a->frames.empty()) {
      simulation.run();
    } else {
      recorder.emplace(a->frames, sim::FrameOptions{a->fps, width, height, a->clearance_colours},
                       sim::executedPaths(scenario, simulation.trajectory()));
      frames = recorder->record(simulation);
    }
    const json report = sim::simReportJson(simulation, a->scenario, a->plan, frames);
    sim::writeSimReport(a->out, report, "--out");
    // The frames reach their folder last: a SIM.json that cannot be written leaves none
    // (issue 13, item 14); a move that fails takes the SIM.json that names them back.
    if (recorder) {
      try {
        recorder->commit();
      } catch (const InputError&) {
        if (!isStandardOutput(a->out)) std::remove(a->out.c_str());
        throw;
      }
    }
    json printed = report.at("summary");
    if (frames) printed["frames"] = report.at("settings").at("frames");
    summaryStream(a->out) << jsonText(printed, 2) << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
