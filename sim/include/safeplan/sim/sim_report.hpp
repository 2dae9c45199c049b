#pragma once
// SIM.json (issue 5): the settings, the per-step series and the summary of a simulation run.
//
//   {"settings": {scenario, plan, physics_rate, control_rate, duration, distance_model,
//                 distance_source, proximity_threshold, velocity_scale, ...},
//    "joint_names": [...], "humans": [...],
//    "series": {"t": [...], "q": [[...], ...], "q_desired": [[...], ...], "tracking_error": [...],
//               "min_distance": {"object": [...], "limb": [...], "torso": [...], "head": [...]},
//               "weighted_clearance": [...], "awareness": {PERSON: [...], ...},
//               "contacts": [{"t", "link", "part", "impulse"}, ...]},
//    "summary": {...}}
// Distances in metres (null where there is no obstacle of a category), angles in radians,
// times in seconds, impulses in N s.
#include <string>

#include <nlohmann/json.hpp>

#include "safeplan/sim/simulation.hpp"

namespace safeplan::sim {

/// The summary alone (also printed by `safeplan simulate`).
nlohmann::json summaryJson(const Simulation& sim, const SimulationSummary& summary);
/// The whole report. `scenario_path` and `plan_path` are recorded in the settings.
nlohmann::json simReportJson(const Simulation& sim, const std::string& scenario_path, const std::string& plan_path);

}  // namespace safeplan::sim
