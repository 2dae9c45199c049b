#include "safeplan/batch/run.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <optional>

#include <sys/resource.h>

#include "safeplan/base/json.hpp"
#include "safeplan/batch/properties.hpp"
#include "safeplan/batch/variation.hpp"
#include "safeplan/geometry/obstacle.hpp"
#include "safeplan/ompl/plan_file.hpp"
#include "safeplan/ompl/planning.hpp"
#include "safeplan/safety/cost.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/frame_recorder.hpp"
#include "safeplan/sim/sim_report.hpp"
#include "safeplan/sim/simulation.hpp"

namespace safeplan::batch {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The peak resident memory of this process so far [MB] (a worker runs many runs, so this is
// an upper bound of the run's own).
double peakMemoryMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

json baseRecord(const RunKey& key) {
  json r;
  r["run"] = key.run;
  r["sample"] = key.sample;
  r["scenario"] = key.scenario;
  r["configuration"] = key.configuration;
  r["seed"] = key.seed;
  r["variation"] = nullptr;
  r["scenario_yaml"] = nullptr;
  r["plan"] = nullptr;
  r["sim"] = nullptr;
  r["frames"] = nullptr;
  r["progress"] = json::array();
  r["path"] = json::array();
  r["profile"] = json::array();
  r["contacts"] = json::array();
  r["properties"] = {{"run", key.run}, {"sample", key.sample}, {"seed", key.seed}, {"scenario", key.scenario},
                     {"approximate solution", false}, {"solved", false}};
  return r;
}

void setStatus(json& r, const std::string& status, RunStatus code, const std::string& reason) {
  r["status"] = status;
  r["reason"] = reason.empty() ? json(nullptr) : json(reason);
  r["properties"]["status"] = static_cast<int>(code);
  r["outcome"]["status"] = status;
}

PlanRequest planRequest(const BatchSpec& batch, const Configuration& c, const RunKey& key) {
  PlanRequest q;
  q.planner = c.planner;
  q.time = batch.planningTime();
  q.iterations = batch.iterations;
  q.threads = c.threads.value_or(batch.threads);
  if (c.alpha) {
    q.alpha_clearance = (*c.alpha)[0];
    q.alpha_awareness = (*c.alpha)[1];
  }
  q.seed = key.seed;
  q.disabled = c.disable;
  if (c.range) q.range = *c.range;
  q.target_clearance = c.target_clearance;
  q.target_awareness = c.target_awareness;
  q.shortening = c.shortening;
  if (batch.reference) q.reference = std::pair<double, double>{(*batch.reference)[0], (*batch.reference)[1]};
  return q;
}

// The g-score of Eq. 2 of a cost against the batch's one fixed reference (Fig. 13's F):
// layer 1, so it increases with the clearance and decreases with the deviation (scalarKey,
// cost.hpp), with the run's own weights. Unset without a reference.
std::optional<double> gScore(const Cost& c, const BatchSpec& batch, const PlanSettings& s) {
  if (!batch.reference || c.empty()) return std::nullopt;
  CostWeights w;
  w.alpha_clearance = s.alpha_clearance;
  w.alpha_awareness = s.alpha_awareness;
  return scalarKey(c, Cost::of((*batch.reference)[0], (*batch.reference)[1]), w);
}

json progressRow(const PlanSample& s, const BatchSpec& batch, const PlanSettings& settings) {
  json row = {{"time", s.time}, {"solved", s.solved}};
  if (s.solved) row["ompl cost"] = finiteOrNull(s.ompl_cost);
  // Every planner's best solution so far in the bi-objective cost (plan() scores the OMPL
  // baselines' intermediate solutions with it too).
  if (s.best) {
    row["best cost"] = finiteOrNull(gScore(*s.best, batch, settings));
    row["g score"] = row["best cost"];
    row["best weighted clearance"] = finiteOrNull(s.best->clearance.layer1);
    row["best awareness"] = finiteOrNull(s.best->awareness.layer1);
    row["best weighted clearance layer2"] = finiteOrNull(s.best->clearance.layer2);
    row["best awareness layer2"] = finiteOrNull(s.best->awareness.layer2);
  }
  if (s.birrt) {
    omplx::BiRRTStarCounters counters = s.birrt->counters;
    omplx::forEachCounter(
        [&](const char* name, std::uint64_t& v) { row[counterProperty(name)] = v; },
        counters);
  }
  return row;
}

void recordPlan(json& r, const PlanOutcome& o, const Scenario& scenario, const std::string& label,
                const BatchSpec& batch) {
  json& p = r["properties"];
  const json plan = planJson(o, scenario, label);
  p["time"] = o.planning_time;
  p["solved"] = o.solved;
  p["first solution time"] = o.solved ? json(o.first_solution_time) : json(nullptr);
  p["cpu time"] = o.cpu_time;
  for (const auto& [name, value] : o.counters) p[counterProperty(name)] = value;
  if (o.solved) {
    p["solution length"] = o.path_length;
    const json& cost = plan.at("cost");
    p["clearance"] = cost.at("clearance");
    p["clearance weight"] = cost.at("weight");
    p["weighted clearance"] = cost.at("weighted_clearance");
    p["awareness"] = cost.at("awareness");
    p["weighted clearance layer2"] = cost.at("weighted_clearance_layer2");
    p["awareness layer2"] = cost.at("awareness_layer2");
    p["g score"] = finiteOrNull(gScore(o.cost.total, batch, o.settings));
    p["goal side weighted clearance layer2"] = finiteOrNull(o.cost_from_goal.clearance.layer2);
    p["goal side awareness layer2"] = finiteOrNull(o.cost_from_goal.awareness.layer2);
    // The planner's own path: the shortening's raw path, or the path itself without one.
    const Cost& raw = o.shortening ? o.shortening->raw_cost.total : o.cost.total;
    p["raw solution length"] = o.shortening ? o.shortening->raw_path_length : o.path_length;
    p["raw weighted clearance"] = finiteOrNull(raw.clearance.layer1);
    p["raw awareness"] = finiteOrNull(raw.awareness.layer1);
    p["shortening time"] = o.shortening ? json(o.shortening->time) : json(nullptr);
    for (const ProfilePoint& q : o.profile) {
      r["profile"].push_back({finiteOrNull(q.s), finiteOrNull(q.weighted_clearance), finiteOrNull(q.awareness)});
    }
    r["path"] = plan.at("path");
  }
  for (const PlanSample& s : o.timeline) r["progress"].push_back(progressRow(s, batch, o.settings));
  r["plan"] = plan;
  r["outcome"]["solved"] = o.solved;
  r["outcome"]["path"] = plan.at("path");
  r["outcome"]["cost"] = plan.at("cost");
  r["outcome"]["path_length"] = plan.at("path_length");
  r["outcome"]["counters"] = o.counters;
  r["outcome"]["cost_from_goal"] = plan.contains("cost_from_goal") ? plan.at("cost_from_goal") : json(nullptr);
  r["outcome"]["profile"] = r["profile"];
}

void recordSimulation(json& r, const sim::Simulation& simulation) {
  const sim::SimulationSummary s = simulation.summary();
  json& p = r["properties"];
  p["sim goal reached"] = s.goal_reached;
  p["sim execution time"] = s.trajectory_duration;
  const char* names[4] = {"object", "limb", "torso", "head"};
  for (int c = 0; c < 4; ++c) {
    p[std::string("sim min clearance ") + names[c]] = finiteOrNull(s.min_clearance[static_cast<std::size_t>(c)].distance);
  }
  p["sim min weighted clearance"] = finiteOrNull(s.min_weighted.distance);
  p["sim max awareness"] = s.max_awareness;
  p["sim time near humans"] = s.time_near_humans;
  p["sim contacts"] = s.contacts.size();
  double impulse = 0.0;
  for (const sim::ContactSummary& c : s.contacts) {
    impulse += c.total_impulse;
    r["contacts"].push_back({{"link", c.link},
                             {"other", c.other},
                             {"first_time", c.first_time},
                             {"last_time", c.last_time},
                             {"total_impulse", c.total_impulse},
                             {"steps", c.steps}});
  }
  p["sim contact impulse"] = impulse;
  p["sim self contacts"] = s.self_contacts.size();
  double displacement = 0.0;
  for (const sim::BalloonSummary& b : s.balloons) displacement = std::max(displacement, b.max_displacement);
  p["sim max balloon displacement"] = s.balloons.empty() ? json(nullptr) : json(displacement);
  p["sim tracking rms"] = s.tracking_rms;
  p["sim tracking max"] = s.tracking_max;
  p["sim plan weighted clearance"] = finiteOrNull(s.plan_weighted_clearance);
  p["sim trajectory weighted clearance"] = finiteOrNull(s.trajectory_weighted_clearance);
  p["sim executed weighted clearance"] = finiteOrNull(s.executed_weighted_clearance);
  p["sim blends"] = s.blends;
  r["sim"] = sim::summaryJson(simulation, s);
  r["outcome"]["sim"] = r["sim"];
}

}  // namespace

std::string framesFolder(const BatchSpec& batch, const RunKey& key) {
  return "frames/run-" + std::to_string(key.run) + "-" + batch.plannerName(key.scenario, key.configuration) + "-k" +
         std::to_string(key.sample);
}

json failedRun(const RunKey& key, const std::string& reason) {
  json r = baseRecord(key);
  setStatus(r, "failed", RunStatus::Crash, reason);
  return r;
}

json executeRun(const BatchSpec& batch, const RunKey& key, const std::string& results_dir) {
  const VariedScenario varied = varyScenario(batch, key);
  return runScenario(batch, key, varied.yaml, varied.drawn, results_dir, nullptr);
}

json runScenario(const BatchSpec& batch, const RunKey& key, const std::string& scenario_yaml, const json& variation,
                 const std::string& results_dir, const ReplayFiles* replay) {
  const auto t0 = Clock::now();
  json r = baseRecord(key);
  // Every way out of the run records its wall time and the worker's memory.
  const auto finished = [&r, t0]() -> json {
    r["properties"]["wall time"] = secondsSince(t0);
    r["properties"]["memory"] = peakMemoryMb();
    return r;
  };
  const Configuration& c = batch.configurations.at(key.configuration);
  const std::string label = batch.scenarios.at(key.scenario) + " (run " + std::to_string(key.run) + ")";
  r["variation"] = variation;
  r["scenario_yaml"] = scenario_yaml;
  r["outcome"] = {{"variation", variation}};

  std::optional<Scenario> scenario;
  std::optional<PlanOutcome> outcome;
  try {
    scenario = parseScenario(scenario_yaml, label);
    const auto tp = Clock::now();
    outcome = plan(*scenario, planRequest(batch, c, key));
    r["properties"]["plan wall time"] = secondsSince(tp);
  } catch (const RootError& e) {
    // The planner's model finds the (varied) start or every goal not free.
    const bool start = e.root() == RootError::Root::Start;
    setStatus(r, start ? "invalid start" : "invalid goal", start ? RunStatus::InvalidStart : RunStatus::InvalidGoal,
              e.what());
    return finished();
  } catch (const InputError& e) {
    // A varied start or goal that is not free is a result of the draw, recorded as such
    // (never retried with another draw). Anything else in the input is the run's failure.
    const std::string& field = e.field();
    if (field == "start") {
      setStatus(r, "invalid start", RunStatus::InvalidStart, e.what());
    } else if (field.rfind("goal", 0) == 0) {
      setStatus(r, "invalid goal", RunStatus::InvalidGoal, e.what());
    } else {
      setStatus(r, "failed", RunStatus::Crash, e.what());
    }
    return finished();
  }
  recordPlan(r, *outcome, *scenario, label, batch);
  if (replay) writePlanFile((std::filesystem::path(replay->dir) / "PLAN.json").string(), *outcome, *scenario, label, "--out");
  setStatus(r, outcome->solved ? "solved" : "unsolved", outcome->solved ? RunStatus::ExactSolution : RunStatus::Timeout,
            "");

  if (c.simulate.value_or(batch.simulate) && outcome->solved) {
    const auto ts = Clock::now();
    const PlanPath path{label, outcome->path};
    sim::SimulationOptions options;
    options.trajectory.kind = c.trajectory;
    sim::Simulation simulation(*scenario, path, options);
    const bool render = replay ? replay->frames
                               : batch.frames && std::find(batch.frames->samples.begin(), batch.frames->samples.end(),
                                                           key.sample) != batch.frames->samples.end();
    std::optional<sim::FrameRecording> recording;
    std::optional<sim::FrameRecorder> recorder;
    if (render) {
      const FrameSpec spec = batch.frames.value_or(FrameSpec{});
      const std::string folder = replay ? std::string("frames") : framesFolder(batch, key);
      recorder.emplace((std::filesystem::path(replay ? replay->dir : results_dir) / folder).string(),
                       sim::FrameOptions{spec.fps, spec.width, spec.height, false},
                       sim::executedPaths(*scenario, simulation.trajectory()));
      recording = recorder->record(simulation);
      r["frames"] = folder;
    } else {
      simulation.run();
    }
    recordSimulation(r, simulation);
    if (replay) {
      const std::string dir = replay->dir;
      sim::writeSimReport((std::filesystem::path(dir) / "SIM.json").string(),
                          sim::simReportJson(simulation, (std::filesystem::path(dir) / "scenario.yaml").string(),
                                             (std::filesystem::path(dir) / "PLAN.json").string(), recording),
                          "--out");
    }
    // The frames move into their folder only once the run's report is written, as simulate's
    // do (issue 13, item 14): a replay whose SIM.json fails leaves no frames.
    if (recorder) recorder->commit();
    r["properties"]["sim wall time"] = secondsSince(ts);
  }
  return finished();
}

}  // namespace safeplan::batch
