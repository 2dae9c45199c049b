#include "safeplan/ompl/plan_file.hpp"
#include "safeplan/base/input_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "safeplan/base/output_target.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/base/json.hpp"

namespace safeplan {

using nlohmann::json;

namespace {
// "name[i]", built by appending: GCC 12 -O3 reports a false -Wrestrict on "literal" + string.
std::string indexed(std::string name, std::size_t i) {
  name += '[';
  name += std::to_string(i);
  name += ']';
  return name;
}

// Every planner's sample has "cost" (the best solution's, Eq. 7, both layers; see
// PlanSample for what "best" is for the OMPL planners) and "g_score" (Eq. 2 against the
// reference), null before a solution; BiRRTStar's also the counters, the OMPL planners' their
// own objective's cost of their current solution.
json sampleJson(const PlanSample& s) {
  json j = {{"time", s.time}, {"solved", s.solved}};
  j["cost"] = s.best ? costJson(*s.best) : json(nullptr);
  j["g_score"] = s.g_score ? finiteOrNull(*s.g_score) : json(nullptr);
  if (s.birrt) {
    const omplx::ProgressSample& p = *s.birrt;
    j["improvement"] = p.improvement;
    omplx::forEachCounter([&](const char* name, std::uint64_t v) { j[name] = v; }, p.counters);
  } else {
    j["ompl_cost"] = s.solved ? finiteOrNull(s.ompl_cost) : json(nullptr);
  }
  return j;
}
}  // namespace

PlanPath readPlanFile(const std::string& path, const JointGroup& group) {
  return parsePlan(readInputFile(path, "the plan file"), path, group);
}

PlanPath parsePlan(const std::string& text, const std::string& source, const JointGroup& group) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // a syntax error, or a number beyond double (1e400)
    throw InputError(source, 0, "", std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(source, 0, "", "expected an object with \"joint_names\" and \"path\"");
  for (const char* key : {"joint_names", "path"}) {
    if (!j.contains(key)) throw InputError(source, 0, key, "missing required field");
  }
  const json& names = j["joint_names"];
  if (!names.is_array()) throw InputError(source, 0, "joint_names", "expected a list of joint names");
  // column_of[g]: the column of group joint g in the file's rows.
  std::vector<int> column_of(group.dof(), -1);
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string field = indexed("joint_names", c);
    if (!names[c].is_string()) throw InputError(source, 0, field, "expected a joint name (string)");
    const std::string name = names[c].get<std::string>();
    const int g = group.indexOf(name);
    if (g < 0) throw InputError(source, 0, field, "unknown joint '" + name + "' (not in the robot's joint group)");
    if (column_of[static_cast<std::size_t>(g)] >= 0) throw InputError(source, 0, field, "joint '" + name + "' given twice");
    column_of[static_cast<std::size_t>(g)] = static_cast<int>(c);
  }
  for (std::size_t g = 0; g < group.dof(); ++g) {
    if (column_of[g] < 0) {
      throw InputError(source, 0, "joint_names", "missing the group joint '" + group.jointNames()[g] + "'");
    }
  }
  const json& rows = j["path"];
  if (!rows.is_array() || rows.empty()) throw InputError(source, 0, "path", "expected a non-empty list of waypoints");
  PlanPath plan;
  plan.source = source;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string field = indexed("path", r);
    if (!rows[r].is_array() || rows[r].size() != names.size()) {
      throw InputError(source, 0, field,
                       "expected a list of " + std::to_string(names.size()) + " joint values, one per joint_names entry");
    }
    Eigen::VectorXd q(static_cast<Eigen::Index>(group.dof()));
    for (std::size_t g = 0; g < group.dof(); ++g) {
      const auto c = static_cast<std::size_t>(column_of[g]);
      const json& v = rows[r][c];
      const std::string vf = indexed(field, c);
      if (!v.is_number()) throw InputError(source, 0, vf, "expected a number (radians)");
      const double x = v.get<double>();
      const auto e = static_cast<Eigen::Index>(g);
      if (!std::isfinite(x) || x < group.lowerLimits()[e] || x > group.upperLimits()[e]) {
        throw InputError(source, 0, vf,
                         "joint '" + group.jointNames()[g] + "' value " + numberText(x) + " is outside its limits [" +
                             numberText(group.lowerLimits()[e]) + ", " + numberText(group.upperLimits()[e]) + "]");
      }
      q[e] = x;
    }
    plan.path.push_back(std::move(q));
  }
  return plan;
}

json costJson(const Cost& c) {
  return {{"weighted_clearance", finiteOrNull(c.clearance.layer1)},
          {"weighted_clearance_layer2", finiteOrNull(c.clearance.layer2)},
          {"awareness", finiteOrNull(c.awareness.layer1)},
          {"awareness_layer2", finiteOrNull(c.awareness.layer2)}};
}

json pathCostJson(const PathCost& c, const DistanceEngine& engine) {
  if (!c.valid || c.total.empty()) return nullptr;
  json out = costJson(c.total);
  // The segment whose weighted clearance is the path's (layer 1 is the minimum over them).
  const SegmentCost* limiting = nullptr;
  for (const SegmentCost& s : c.segments) {
    if (limiting == nullptr || s.cost.clearance.layer1 < limiting->cost.clearance.layer1) limiting = &s;
  }
  const ClearanceResult& r = limiting->clearance;
  out["clearance"] = finiteOrNull(r.clearance);
  out["weight"] = r.weight;
  out["link"] = r.link_slot.valid() ? json(engine.linkName(r.link_slot)) : json(nullptr);
  out["obstacle"] = r.obstacle >= 0 ? json(engine.obstacles()[static_cast<std::size_t>(r.obstacle)].name) : json(nullptr);
  return out;
}

json planJson(const PlanOutcome& r, const Scenario& scenario, const std::string& scenario_label) {
  const PlanSettings& s = r.settings;
  json settings = {{"time", s.time},         {"iterations", s.iterations},         {"threads", s.threads},
                   {"alpha", {s.alpha_clearance, s.alpha_awareness}},            {"epsilon", s.epsilon},
                   {"sphere_tolerance", s.sphere_tolerance}, {"exact_below", s.exact_below}, {"range", s.range},       {"goal_states", s.goal_states},       {"awareness_threshold", scenario.awareness.threshold},
                   {"awareness_resolution", scenario.awareness.resolution}};
  settings["reference"] = s.reference ? json({s.reference->first, s.reference->second}) : json(nullptr);
  const bool safe = s.shortening == Shortener::SafetyPreserving;
  settings["shortening"] = shortenerName(s.shortening);
  settings["shorten_attempts"] = safe ? json(s.shorten_attempts) : json(nullptr);
  settings["shorten_time"] = safe ? json(s.shorten_time) : json(nullptr);
  if (s.planner == "birrtstar") {
    json features = json::object();
    for (const std::string& f : omplx::BiRRTStarFeatures::names()) features[f] = s.features.value(f);
    settings["features"] = features;
    settings["target_clearance"] = s.target_clearance ? json(*s.target_clearance) : json(nullptr);
    settings["target_awareness"] = s.target_awareness ? json(*s.target_awareness) : json(nullptr);
  }
  const auto rows = [](const std::vector<Eigen::VectorXd>& waypoints) {
    json out = json::array();
    for (const auto& q : waypoints) out.push_back(std::vector<double>(q.data(), q.data() + q.size()));
    return out;
  };
  // "path" is what a simulation executes (the shortened path when shortened); the planner's
  // own path and its cost stay beside it.
  json shortening = nullptr;
  if (r.shortening) {
    const Shortening& sh = *r.shortening;
    shortening = {{"by", shortenerName(sh.by)},
                  {"raw_path", rows(sh.raw_path)},
                  {"raw_cost", pathCostJson(sh.raw_cost, r.model->engine())},
                  {"raw_path_length", sh.raw_path_length},
                  {"attempts", sh.attempts},
                  {"accepted", sh.accepted},
                  {"improving", sh.improving},
                  {"clock_ended", sh.clock_ended},
                  {"time", sh.time}};
  }
  json timeline = json::array();
  for (const PlanSample& p : r.timeline) timeline.push_back(sampleJson(p));
  json profile = json::array();
  for (const ProfilePoint& p : r.profile) {
    profile.push_back({{"s", p.s}, {"weighted_clearance", finiteOrNull(p.weighted_clearance)}, {"awareness", p.awareness}});
  }
  return {{"scenario", scenario_label},
          {"planner", s.planner},
          {"settings", settings},
          {"seed", s.seed},
          {"solved", r.solved},
          {"first_solution_time", r.solved ? json(r.first_solution_time) : json(nullptr)},
          {"planning_time", r.planning_time},
          {"cpu_time", r.cpu_time},
          {"joint_names", r.joint_names},
          {"tips", scenario.scene.group->tipLinks()},
          {"path", rows(r.path)},
          {"executes", r.shortening ? "shortened path" : "planner's path"},
          {"shortening", shortening},
          {"cost", r.solved ? pathCostJson(r.cost, r.model->engine()) : json(nullptr)},
          {"cost_from_goal", r.solved && !r.cost_from_goal.empty() ? costJson(r.cost_from_goal) : json(nullptr)},
          {"profile", profile},
          {"path_length", r.solved ? json(r.path_length) : json(nullptr)},
          {"timeline", timeline},
          {"counters", r.counters}};
}

void writePlanFile(const std::string& target, const PlanOutcome& outcome, const Scenario& scenario,
                   const std::string& scenario_label, const std::string& field) {
  writeTextOutput(target, jsonText(planJson(outcome, scenario, scenario_label), 1) + "\n", field);
}

}  // namespace safeplan
