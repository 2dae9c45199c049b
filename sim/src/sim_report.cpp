#include "safeplan/sim/sim_report.hpp"

#include <cmath>

#include "safeplan/base/output_target.hpp"
#include "safeplan/base/json.hpp"

namespace safeplan::sim {
namespace {

using nlohmann::json;

json vector(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

constexpr const char* kCategories[4] = {"object", "limb", "torso", "head"};

json pairJson(const Simulation& sim, const PairDistance& p) {
  const auto& links = sim.world().scenario().scene.robot->links();
  json j = {{"distance", finiteOrNull(p.distance)}};
  if (p.link >= 0) j["link"] = links[static_cast<std::size_t>(p.link)].name;
  if (p.obstacle >= 0) j["obstacle"] = sim.world().obstacles()[static_cast<std::size_t>(p.obstacle)].name;
  return j;
}

}  // namespace

json summaryJson(const Simulation& sim, const SimulationSummary& s) {
  json clearance = json::object();
  for (std::size_t c = 0; c < 4; ++c) {
    json j = pairJson(sim, s.min_clearance[c]);
    if (std::isfinite(s.min_clearance[c].distance)) j["t"] = s.min_clearance_time[c];
    clearance[kCategories[c]] = j;
  }
  json weighted = pairJson(sim, s.min_weighted);
  if (std::isfinite(s.min_weighted.distance)) weighted["t"] = s.min_weighted_time;
  json awareness = json::object();
  const auto& people = sim.world().humans();
  for (std::size_t h = 0; h < people.size(); ++h) awareness[people[h].name()] = s.max_awareness_per_human[h];
  json awareness_per_tip = json::object();
  const auto& tips = sim.world().scenario().scene.group->tipLinks();
  for (std::size_t t = 0; t < tips.size(); ++t) awareness_per_tip[tips[t]] = s.max_awareness_per_tip[t];
  json contacts = json::array();
  for (const ContactSummary& c : s.contacts) {
    contacts.push_back({{"link", c.link},
                        {"part", c.other},
                        {"first_t", c.first_time},
                        {"last_t", c.last_time},
                        {"total_impulse", c.total_impulse},
                        {"steps", c.steps}});
  }
  json self_contacts = json::array();
  for (const SelfContactSummary& c : s.self_contacts) {
    self_contacts.push_back({{"link", c.link}, {"other", c.other}, {"first_t", c.first_time}, {"last_t", c.last_time}, {"steps", c.steps}});
  }
  json balloons = json::array();
  for (const BalloonSummary& b : s.balloons) {
    balloons.push_back({{"name", b.name}, {"max_displacement", b.max_displacement}, {"final_displacement", b.final_displacement}});
  }
  return {{"min_clearance", clearance},
          {"min_weighted_clearance", weighted},
          {"max_awareness_deviation", s.max_awareness},
          {"max_awareness_deviation_per_human", awareness},
          {"max_awareness_deviation_per_tip", awareness_per_tip},
          {"time_near_humans", s.time_near_humans},
          {"proximity_threshold", sim.options().proximity_threshold},
          {"contact_count", s.contacts.size()},
          {"contacts", contacts},
          {"self_contact_count", s.self_contacts.size()},
          {"self_contacts", self_contacts},
          {"balloons", balloons},
          {"tracking_rms", s.tracking_rms},
          {"tracking_max", s.tracking_max},
          {"goal_reached", s.goal_reached},
          {"goal_error", s.goal_error},
          {"duration", s.duration},
          {"trajectory_duration", s.trajectory_duration},
          // The plan's clearance, the bound on the commanded curve's and the simulated arm's in
          // the planned scene (all by the planner's model), and the blends (issue 14);
          // min_weighted_clearance is what the arm measured in the scene as it moved.
          {"plan_weighted_clearance", finiteOrNull(s.plan_weighted_clearance)},
          {"executed_weighted_clearance", finiteOrNull(s.executed_weighted_clearance)},
          {"trajectory_weighted_clearance", finiteOrNull(s.trajectory_weighted_clearance)},
          {"blends", {{"count", s.blends}, {"reduced", s.blends_reduced}, {"removed", s.blends_removed}}}};
}

json framesJson(const FrameRecording& frames) {
  return {{"folder", frames.folder},
          {"count", frames.count},
          {"fps", frames.options.fps},
          {"size", {frames.options.width, frames.options.height}},
          {"video", frames.video ? json(*frames.video) : json(nullptr)}};
}

json simReportJson(const Simulation& sim, const std::string& scenario_path, const std::string& plan_path,
                   const std::optional<FrameRecording>& frames) {
  const SimulationOptions& o = sim.options();
  const Scenario& sc = sim.world().scenario();
  json settings = {{"scenario", scenario_path},
                   {"plan", plan_path},
                   {"frame", sc.scene.robot->rootLink()},
                   {"physics_rate", o.physics.physics_rate},
                   {"control_rate", o.control_rate},
                   {"duration", sim.duration()},
                   {"settle_time", o.settle_time},
                   {"gravity", o.physics.gravity},
                   {"velocity_scale", o.velocity_scale},
                   {"trajectory", trajectoryKindName(o.trajectory.kind)},
                   {"max_deviation", o.trajectory.max_deviation},
                   {"blend_margin", o.trajectory.blend_margin},
                   {"acceleration_per_velocity", o.acceleration_per_velocity},
                   {"motor_position_gain", o.physics.motor_position_gain},
                   {"motor_velocity_gain", o.physics.motor_velocity_gain},
                   {"shape_margin", o.physics.shape_margin},
                   {"proximity_threshold", o.proximity_threshold},
                   {"goal_tolerance", o.goal_tolerance},
                   {"distance_model", distanceModelName(o.distance_model)},
                   {"distance_source", "safeplan distance engine at the simulated poses"},
                   {"awareness_threshold", sc.awareness.threshold},
                   // The end effectors: awareness is measured at each and reported as the
                   // worst over them, per person, and per tip.
                   {"tips", sc.scene.group->tipLinks()}};
  if (frames) settings["frames"] = framesJson(*frames);
  json t = json::array(), q = json::array(), qd = json::array(), err = json::array(), weighted = json::array();
  json executed = json::array();
  json per_category = json::object();
  for (const char* c : kCategories) per_category[c] = json::array();
  json awareness = json::object();
  const auto& people = sim.world().humans();
  for (const auto& p : people) awareness[p.name()] = json::array();
  const auto& tips = sc.scene.group->tipLinks();
  json awareness_per_tip = json::object();
  for (const auto& tip : tips) awareness_per_tip[tip] = json::array();
  json contacts = json::array(), self_contacts = json::array();
  const auto& links = sc.scene.robot->links();
  for (const StepRecord& r : sim.steps()) {
    t.push_back(r.time);
    q.push_back(vector(r.q));
    qd.push_back(vector(r.q_desired));
    err.push_back(r.tracking_error);
    for (std::size_t c = 0; c < 4; ++c) per_category[kCategories[c]].push_back(finiteOrNull(r.measurement.category_min[c].distance));
    weighted.push_back(finiteOrNull(r.measurement.weighted.distance));
    executed.push_back(finiteOrNull(r.executed_clearance));
    for (std::size_t h = 0; h < people.size(); ++h) awareness[people[h].name()].push_back(r.measurement.awareness[h]);
    for (std::size_t t = 0; t < tips.size(); ++t) awareness_per_tip[tips[t]].push_back(r.measurement.tip_awareness[t]);
    for (const ContactRecord& c : r.contacts) {
      contacts.push_back({{"t", c.time}, {"link", c.link}, {"part", c.other}, {"impulse", c.impulse}});
    }
    for (const auto& [a, b] : r.measurement.self_contacts) {
      self_contacts.push_back(
          {{"t", r.time}, {"link", links[static_cast<std::size_t>(a)].name}, {"other", links[static_cast<std::size_t>(b)].name}});
    }
  }
  json names = json::array();
  for (const auto& n : sc.scene.group->jointNames()) names.push_back(n);
  json humans = json::array();
  for (const auto& p : people) humans.push_back(p.name());
  return {{"settings", settings},
          {"joint_names", names},
          {"humans", humans},
          {"series",
           {{"t", t},
            {"q", q},
            {"q_desired", qd},
            {"tracking_error", err},
            {"min_distance", per_category},
            {"weighted_clearance", weighted},
            {"executed_weighted_clearance", executed},
            {"awareness", awareness},
            {"awareness_per_tip", awareness_per_tip},
            {"contacts", contacts},
            {"self_contacts", self_contacts}}},
          {"summary", summaryJson(sim, sim.summary())}};
}

void writeSimReport(const std::string& path, const json& report, const std::string& field) {
  // Indented by one space, as SIM.json has always been written: the same bytes for the same run.
  writeTextOutput(path, jsonText(report, 1) + "\n", field);
}

}  // namespace safeplan::sim
