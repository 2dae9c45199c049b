#pragma once
// One run of a batch (issue 11): load the run's varied scenario, plan it with the run's
// configuration and seed, simulate the plan when the batch says so, and gather everything
// results.db records about it. Runs in a worker process; the record goes to the parent,
// which commits it.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "safeplan/batch/batch_file.hpp"

namespace safeplan::batch {

/// The record of a run (what results_db.hpp commits):
///   {"run", "sample", "scenario", "configuration", "seed", "status", "reason",
///    "variation", "scenario_yaml", "plan" (PLAN.json or null), "sim" (summary or null),
///    "frames" (folder relative to the results folder, or null),
///    "properties": {NAME: value, ...}  (runProperties() names; absent = NULL),
///    "progress": [{NAME: value, ...}, ...]  (progressProperties() names),
///    "path": [[q...], ...], "profile": [[s, weighted clearance, awareness], ...],
///    "contacts": [{"link", "other", "first_time", "last_time", "total_impulse", "steps"}],
///    "outcome": {...}  (everything that depends only on scenario, configuration and seed)}
/// status: "solved", "unsolved", "invalid start", "invalid goal" or "failed" (reason says why).
/// Frames (when the batch renders this sample) are written under results_dir.
nlohmann::json executeRun(const BatchSpec& batch, const RunKey& key, const std::string& results_dir);

/// Where a replayed run writes its files: DIR/PLAN.json, DIR/SIM.json and, with `frames`,
/// DIR/frames/ (the frames of the batch's own runs go under the results folder).
struct ReplayFiles {
  std::string dir;
  bool frames = false;
};

/// executeRun() on a given scenario text (`variation`: what was drawn for it): what a
/// replay runs. With `replay`, the run also writes its files there.
nlohmann::json runScenario(const BatchSpec& batch, const RunKey& key, const std::string& scenario_yaml,
                           const nlohmann::json& variation, const std::string& results_dir, const ReplayFiles* replay);

/// The record of a run that did not finish in its worker (crashed, killed, timed out).
nlohmann::json failedRun(const RunKey& key, const std::string& reason);

/// The folder of a run's frames, relative to the results folder.
std::string framesFolder(const BatchSpec& batch, const RunKey& key);

}  // namespace safeplan::batch
