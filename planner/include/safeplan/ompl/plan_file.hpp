#pragma once
// PLAN.json: the one reader and the one writer of the plan file that plan() results are
// saved as and that the simulation executes.
//   {"scenario": ..., "planner": ..., "settings": {..., "reference": [c, a] | null}, "seed": ...,
//    "solved": ..., "first_solution_time": ..., "planning_time": ..., "cpu_time": ...,
//    "joint_names": ["right_s0", ...], "tips": ["right_gripper", ...], "path": [[q0, q1, ...], ...],
//    "cost": {...}, "cost_from_goal": {...},
//    "profile": [{"s": .., "weighted_clearance": .., "awareness": ..}, ...],
//    "path_length": ..., "timeline": [{"time", "solved", "cost", "g_score", ...}, ...],
//    "counters": {...}}
// Rows list the joints in the order of joint_names, radians; times in seconds, clearances
// in metres, awareness deviations in radians. "tips" are the group's end effectors (both
// arms: right_gripper and left_gripper): every awareness deviation is the worst over them
// (and over the people), and the profile's "s" is their travel, the farthest-moving tip's
// from sample to sample (cost_profile.hpp). The reader needs only joint_names and path
// (a PATH.json is a PLAN.json without the rest); every problem is an InputError naming the
// file and the field: malformed JSON, a missing key, an unknown or repeated joint, a group
// joint missing, a row of the wrong length, a value that is not a number or outside the
// limits.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/model/joint_group.hpp"
#include "safeplan/ompl/planning.hpp"
#include "safeplan/safety/cost.hpp"
#include "safeplan/safety/path_cost.hpp"

namespace safeplan {

/// What the reader takes from a plan file.
struct PlanPath {
  std::string source;                  ///< file path
  std::vector<Eigen::VectorXd> path;   ///< waypoints in the group's joint order [rad]
};

PlanPath readPlanFile(const std::string& path, const JointGroup& group);
/// The same from text; `source` names it in errors.
PlanPath parsePlan(const std::string& text, const std::string& source, const JointGroup& group);

/// PLAN.json's content for a plan() outcome; `scenario_label` is written as "scenario".
nlohmann::json planJson(const PlanOutcome& outcome, const Scenario& scenario, const std::string& scenario_label);
/// Writes planJson() to `target` whole or not at all (AtomicFile), or to standard output for
/// "-" (output_target.hpp); `field` names the option or setting that gave the target, for errors.
void writePlanFile(const std::string& target, const PlanOutcome& outcome, const Scenario& scenario,
                   const std::string& scenario_label, const std::string& field);

/// A state's or segment's cost (Eq. 3, 4), both layers: weighted clearance wf * delta [m]
/// and awareness deviation [rad]; infinite values as null.
nlohmann::json costJson(const Cost& c);
/// A valid path's cost (Eq. 7), both layers, and the pair that sets its weighted clearance:
/// "clearance" is that pair's distance delta [m], "weighted_clearance" = weight * clearance.
/// null for a path without segments.
nlohmann::json pathCostJson(const PathCost& c, const DistanceEngine& engine);

}  // namespace safeplan
