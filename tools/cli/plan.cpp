// safeplan plan SCENARIO [--planner P] [--time S] [--iterations N] [--threads N] [--alpha A1,A2]
//                        [--seed K] [--disable FEATURE,...] [--range R]
//                        [--target-clearance M] [--target-awareness RAD]
//                        [--reference CLEARANCE,AWARENESS] --out PLAN.json
// Plans the scenario with the named planner and writes PLAN.json (whole or not at all).
// Exit status: 0 solved, 3 no solution found in time, 2 bad input.
#include <iostream>
#include <tuple>
#include <utility>
#include <memory>
#include <sstream>

#include <ompl/util/Console.h>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/ompl/plan_file.hpp"
#include "safeplan/ompl/planning.hpp"
#include "safeplan/scenario/scenario.hpp"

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

// "X,Y": two numbers, or an InputError naming `option` that says what was `expected`.
std::pair<double, double> parsePair(const std::string& text, const std::string& option, const std::string& expected) {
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
    ok = ok && used == parts[i].size();
  }
  if (!ok) throw InputError("command line", 0, option, "expected " + expected + ", got '" + text + "'");
  return {a[0], a[1]};
}

// "A1,A2": two numbers (the library checks that they are weights summing to 1, §4.1).
std::pair<double, double> parseAlpha(const std::string& text) {
  return parsePair(text, "--alpha", "two weights A1,A2 (numbers)");
}

}  // namespace

Runner addPlan(CLI::App& app) {
  struct Args {
    std::string scenario, out, planner = "birrtstar", alpha, disable, reference, shortening = "safe";
    double time = 0.0, range = omplx::kDefaultRange, target_clearance = 0.0, target_awareness = 0.0, sphere_tolerance = 0.0;
    double exact_below = 0.0;
    std::uint64_t iterations = 0, seed = 0, shorten_attempts = 200;
    int threads = -1;
    bool shorten = true;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("plan", "plan a scenario and write PLAN.json");
  cmd->add_option("scenario", a->scenario, "scenario file (YAML)")->required();
  cmd->add_option("--planner", a->planner, "birrtstar (default) or an OMPL baseline: " + [] {
    std::string names;
    for (const auto& n : plannerNames()) names += (names.empty() ? "" : ",") + n;
    return names;
  }());
  auto* time = cmd->add_option("--time", a->time, "planning time [s] (default: the scenario's)");
  cmd->add_option("--iterations", a->iterations, "iteration limit; whichever of time and iterations ends first")
      ->check(finiteWithin(0, 1e15));
  auto* threads = cmd->add_option("--threads", a->threads, "planner instances (birrtstar; 0: one per core)");
  cmd->add_option("--alpha", a->alpha, "weights A1,A2 of clearance and awareness (Eq. 2)");
  auto* seed = cmd->add_option("--seed", a->seed, "random seed (default: the scenario's)")->check(finiteWithin(0, 1e15));
  cmd->add_option("--disable", a->disable, "BiRRTStar features to switch off ('all' for every one): " + [] {
    std::string names;
    for (const auto& n : omplx::BiRRTStarFeatures::names()) names += (names.empty() ? "" : ",") + n;
    return names;
  }());
  auto* range = cmd->add_option("--range", a->range, [] {
    std::ostringstream text;
    text << "steering step [rad] of the RRT-family planners (default: the scenario's planner.range, else "
         << omplx::kDefaultRange << ")";
    return text.str();
  }());
  auto* target_c = cmd->add_option("--target-clearance", a->target_clearance,
                                   "birrtstar: stop once the weighted clearance reaches this [m]");
  auto* target_a = cmd->add_option("--target-awareness", a->target_awareness,
                                   "birrtstar: stop once the awareness deviation is at most this [rad]");
  cmd->add_option("--reference", a->reference,
                  "fixed reference cost CLEARANCE,AWARENESS [m],[rad] of the timeline's g-score (Eq. 2; "
                  "default: the first solution's cost)");
  auto* tolerance = cmd->add_option("--sphere-tolerance", a->sphere_tolerance,
                                    "covering tolerance [m] of the planner's sphere model (default: the scenario's, else 0.01)");
  auto* exact = cmd->add_option("--exact-below", a->exact_below,
                                "pairs nearer than this [m] are measured with the exact model (0: spheres only; "
                                "default: the scenario's)");
  auto* shorten = cmd->add_flag("--shorten,!--no-shorten", a->shorten,
                                "shorten the planner's path without making it less safe on either objective "
                                "(default), or keep it as the planner made it");
  cmd->add_option("--shortening", a->shortening,
                  "safe (--shorten, the default), none (--no-shorten) or ompl-simplify-max (OMPL's "
                  "PathSimplifier, path length only: a baseline that may lower the clearance)")
      ->check(CLI::IsMember({"safe", "none", "ompl-simplify-max"}))
      ->excludes(shorten);
  cmd->add_option("--shorten-attempts", a->shorten_attempts, "candidate moves of the shortening (default 200)")
      ->check(finiteWithin(1, 1e6));
  cmd->add_option("--out", a->out, "PLAN.json to write ('-': standard output)")->required();
  return [=]() -> int {
    if (!*cmd) return -1;
    checkOutputFile(a->out, "--out", true);  // before any work (issue 13, item 14)
    Scenario scenario = loadScenario(a->scenario);
    if (*tolerance) setSphereTolerance(scenario, a->sphere_tolerance);
    if (*exact) setExactBelow(scenario, a->exact_below);
    PlanRequest request;
    request.planner = a->planner;
    if (*time) request.time = a->time;
    request.iterations = a->iterations;
    if (*threads) request.threads = a->threads;
    if (!a->alpha.empty()) std::tie(request.alpha_clearance, request.alpha_awareness) = parseAlpha(a->alpha);
    if (*seed) request.seed = a->seed;
    request.disabled = splitCommas(a->disable);
    if (*range) request.range = a->range;
    request.shortening = a->shorten ? parseShortener(a->shortening, "--shortening") : Shortener::None;
    request.shorten_attempts = a->shorten_attempts;
    if (*target_c) request.target_clearance = a->target_clearance;
    if (*target_a) request.target_awareness = a->target_awareness;
    if (!a->reference.empty()) {
      request.reference = parsePair(a->reference, "--reference", "a weighted clearance and a deviation CLEARANCE,AWARENESS (numbers)");
    }

    // OMPL's progress messages on stderr would mix with the tool's own output; warnings and
    // errors still show.
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const PlanOutcome r = plan(scenario, request);
    writePlanFile(a->out, r, scenario, a->scenario, "--out");
    const PlanSettings& s = r.settings;
    std::ostream& summary = summaryStream(a->out);
    summary << s.planner << ": " << (r.solved ? "solved" : "no solution") << " in " << r.planning_time << " s";
    if (r.solved) {
      summary << ", first solution " << r.first_solution_time << " s, weighted clearance "
                << r.cost.total.clearance.layer1 << " m, awareness " << r.cost.total.awareness.layer1 << " rad";
      if (r.shortening) {
        summary << ", shortened from " << r.shortening->raw_path_length << " to " << r.path_length << " rad";
      }
    }
    summary << "; wrote " << (isStandardOutput(a->out) ? "standard output" : a->out) << "\n";
    return r.solved ? kExitOk : kExitUnsolved;
  };
}

}  // namespace safeplan::cli
