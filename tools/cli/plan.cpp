// safeplan plan SCENARIO [--planner P] [--time S] [--iterations N] [--threads N] [--alpha A1,A2]
//                        [--seed K] [--disable FEATURE,...] [--range R]
//                        [--target-clearance M] [--target-awareness RAD] --out PLAN.json
// Plans the scenario with the named planner and writes PLAN.json (whole or not at all).
// Exit status: 0 solved, 3 no solution found in time, 2 bad input.
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include <ompl/util/Console.h>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/error.hpp"
#include "safeplan/planning.hpp"
#include "safeplan/scenario.hpp"

namespace safeplan::cli {
namespace {

constexpr int kExitUnsolved = 3;

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// "A1,A2": both in [0, 1], summing to 1 (paper §4.1).
double parseAlpha(const std::string& text) {
  const auto parts = splitCommas(text);
  double a[2] = {0.0, 0.0};
  bool ok = parts.size() == 2;
  for (std::size_t i = 0; ok && i < 2; ++i) {
    std::size_t used = 0;
    try {
      a[i] = std::stod(parts[i], &used);
    } catch (const std::exception&) {
      ok = false;
    }
    ok = ok && used == parts[i].size() && a[i] >= 0.0 && a[i] <= 1.0;
  }
  if (!ok || std::abs(a[0] + a[1] - 1.0) > 1e-9) {
    throw InputError("command line", 0, "--alpha", "expected two weights A1,A2 in [0, 1] that sum to 1, got '" + text + "'");
  }
  return a[0];
}

json sampleJson(const PlanSample& s) {
  json j = {{"time", s.time}, {"solved", s.solved}};
  if (s.birrt) {
    const omplx::ProgressSample& p = *s.birrt;
    j["improvement"] = p.improvement;
    j["cost"] = s.solved ? costJson(p.best) : json(nullptr);
    j["g_score"] = s.solved ? json(p.g_score) : json(nullptr);
    j["states"] = p.states;
    j["rewire_tests"] = p.rewire_tests;
    j["rejected"] = p.rejected;
    j["pruned"] = p.pruned;
    j["iterations"] = p.iterations;
  } else {
    j["ompl_cost"] = s.solved ? number(s.ompl_cost) : json(nullptr);
  }
  return j;
}

}  // namespace

Runner addPlan(CLI::App& app) {
  struct Args {
    std::string scenario, out, planner = "birrtstar", alpha, disable;
    double time = 0.0, range = 0.4, target_clearance = 0.0, target_awareness = 0.0;
    std::uint64_t iterations = 0, seed = 0;
    int threads = -1;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("plan", "plan a scenario and write PLAN.json");
  cmd->add_option("scenario", a->scenario, "scenario file (YAML)")->required();
  cmd->add_option("--planner", a->planner, "birrtstar (default) or an OMPL baseline")->check(CLI::IsMember(plannerNames()));
  auto* time = cmd->add_option("--time", a->time, "planning time [s] (default: the scenario's)");
  cmd->add_option("--iterations", a->iterations, "iteration limit; whichever of time and iterations ends first");
  auto* threads = cmd->add_option("--threads", a->threads, "planner instances (birrtstar; 0: one per core)");
  cmd->add_option("--alpha", a->alpha, "weights A1,A2 of clearance and awareness (Eq. 2)");
  auto* seed = cmd->add_option("--seed", a->seed, "random seed (default: the scenario's)");
  cmd->add_option("--disable", a->disable, "BiRRTStar features to switch off: " + [] {
    std::string names;
    for (const auto& n : omplx::BiRRTStarFeatures::names()) names += (names.empty() ? "" : ",") + n;
    return names;
  }());
  cmd->add_option("--range", a->range, "steering step [rad] of the RRT-family planners (default 0.4)");
  auto* target_c = cmd->add_option("--target-clearance", a->target_clearance,
                                   "birrtstar: stop once the weighted clearance reaches this [m]");
  auto* target_a = cmd->add_option("--target-awareness", a->target_awareness,
                                   "birrtstar: stop once the awareness deviation is at most this [rad]");
  cmd->add_option("--out", a->out, "PLAN.json to write")->required();
  return [=]() -> int {
    if (!*cmd) return -1;
    const Scenario scenario = loadScenario(a->scenario);
    PlanRequest request;
    request.planner = a->planner;
    if (*time) {
      if (!(a->time > 0.0)) throw InputError("command line", 0, "--time", "expected a positive number of seconds");
      request.time = a->time;
    }
    request.iterations = a->iterations;
    if (*threads) {
      if (a->threads < 0) throw InputError("command line", 0, "--threads", "expected 0 (one per core) or a positive count");
      request.threads = static_cast<unsigned int>(a->threads);
    }
    if (!a->alpha.empty()) request.alpha_clearance = parseAlpha(a->alpha);
    if (*seed) request.seed = a->seed;
    request.disabled = splitCommas(a->disable);
    for (const std::string& f : request.disabled) {
      if (omplx::BiRRTStarFeatures{}.flag(f) == nullptr) {
        throw InputError("command line", 0, "--disable", "unknown feature '" + f + "'");
      }
    }
    if (!(a->range > 0.0)) throw InputError("command line", 0, "--range", "expected a positive joint-space distance [rad]");
    request.range = a->range;
    if (*target_c) request.target_clearance = a->target_clearance;
    if (*target_a) {
      if (!(a->target_awareness >= 0.0)) throw InputError("command line", 0, "--target-awareness", "expected an angle >= 0 [rad]");
      request.target_awareness = a->target_awareness;
    }

    // OMPL's progress messages on stderr would mix with the tool's own output; warnings and
    // errors still show.
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const PlanOutcome r = plan(scenario, request);
    const PlanSettings& s = r.settings;
    json features = json::object();
    for (const std::string& f : omplx::BiRRTStarFeatures::names()) features[f] = s.features.value(f);
    json settings = {{"time", s.time},         {"iterations", s.iterations},         {"threads", s.threads},
                     {"alpha", {s.alpha_clearance, s.alpha_awareness}},            {"epsilon", s.epsilon},
                     {"range", s.range},       {"goal_states", s.goal_states},       {"awareness_threshold", scenario.awareness.threshold},
                     {"awareness_resolution", scenario.awareness.resolution}};
    if (s.planner == "birrtstar") {
      settings["features"] = features;
      settings["target_clearance"] = s.target_clearance ? json(*s.target_clearance) : json(nullptr);
      settings["target_awareness"] = s.target_awareness ? json(*s.target_awareness) : json(nullptr);
    }
    json path = json::array();
    for (const auto& q : r.path) path.push_back(std::vector<double>(q.data(), q.data() + q.size()));
    json timeline = json::array();
    for (const PlanSample& p : r.timeline) timeline.push_back(sampleJson(p));
    json out = {{"scenario", a->scenario},
                {"planner", s.planner},
                {"settings", settings},
                {"seed", s.seed},
                {"solved", r.solved},
                {"first_solution_time", r.solved ? json(r.first_solution_time) : json(nullptr)},
                {"planning_time", r.planning_time},
                {"joint_names", r.joint_names},
                {"path", path},
                {"cost", r.solved ? pathCostJson(r.cost, r.model->engine()) : json(nullptr)},
                {"path_length", r.solved ? json(r.path_length) : json(nullptr)},
                {"timeline", timeline},
                {"counters", r.counters}};
    writeWhole(a->out, out.dump(1) + "\n", "--out");
    std::cout << s.planner << ": " << (r.solved ? "solved" : "no solution") << " in " << r.planning_time << " s";
    if (r.solved) {
      std::cout << ", first solution " << r.first_solution_time << " s, weighted clearance "
                << r.cost.total.clearance.layer1 << " m, awareness " << r.cost.total.awareness.layer1 << " rad";
    }
    std::cout << "; wrote " << a->out << "\n";
    return r.solved ? kExitOk : kExitUnsolved;
  };
}

}  // namespace safeplan::cli
