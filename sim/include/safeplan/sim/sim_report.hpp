#pragma once
// SIM.json (issue 5): the settings, the per-step series and the summary of a simulation run.
//
//   {"settings": {scenario, plan, physics_rate, control_rate, duration, distance_model,
//                 distance_source, proximity_threshold, velocity_scale, ...,
//                 "tips": [TIP, ...]   (the group's end effectors: both arms, two),
//                 "frames": {folder, count, fps, size: [W, H], video}   (recorded runs only)},
//    "joint_names": [...] (every joint of the group), "humans": [...],
//    "series": {"t": [...], "q": [[...], ...], "q_desired": [[...], ...], "tracking_error": [...],
//               "min_distance": {"object": [...], "limb": [...], "torso": [...], "head": [...]},
//               "weighted_clearance": [...],
//               "awareness": {PERSON: [...], ...}      (the worst over the tips),
//               "awareness_per_tip": {TIP: [...], ...} (the worst over the people),
//               "contacts": [{"t", "link", "part", "impulse"}, ...],
//               "self_contacts": [{"t", "link", "other"}, ...]  (the robot touching itself)},
//    "summary": {..., "contacts": [...], "self_contacts": [{link, other, first_t, last_t, steps}],
//                "max_awareness_deviation" (over people, tips and time),
//                "max_awareness_deviation_per_human": {PERSON: ...}, "max_awareness_deviation_per_tip": {TIP: ...}}}
// Distances in metres (null where there is no obstacle of a category), angles in radians,
// times in seconds, impulses in N s; "video" is null when no video was made.
//
// The whole file is built and written here, so that every caller (`safeplan simulate`, a
// batch of runs in one process) writes the same SIM.json.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "safeplan/sim/frame_recorder.hpp"
#include "safeplan/sim/simulation.hpp"

namespace safeplan::sim {

/// The summary alone (also printed by `safeplan simulate`).
nlohmann::json summaryJson(const Simulation& sim, const SimulationSummary& summary);
/// settings.frames of a recorded run.
nlohmann::json framesJson(const FrameRecording& frames);
/// The whole report of a finished run. `scenario_path` and `plan_path` are recorded in the
/// settings, and so is `frames` when the run was recorded.
nlohmann::json simReportJson(const Simulation& sim, const std::string& scenario_path, const std::string& plan_path,
                             const std::optional<FrameRecording>& frames = std::nullopt);
/// Writes `report` to `path` whole or not at all (through a temporary file and a rename), or
/// to standard output for "-".
/// Throws InputError naming the file and `field` (the option that gave the path) when it cannot.
void writeSimReport(const std::string& path, const nlohmann::json& report, const std::string& field = "--out");

}  // namespace safeplan::sim
