// safeplan cost SCENARIO --path PATH.json: the state and segment costs along a path and the
// path's cost, both layers (paper Eq. 3, 4, 7).
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/error.hpp"
#include "safeplan/path_cost.hpp"
#include "safeplan/scenario.hpp"

namespace safeplan::cli {
namespace {

// PATH.json: {"joint_names": [...], "path": [[...], ...]}; rows are reordered into the
// group's joint order. Every problem names the file and the field.
std::vector<Eigen::VectorXd> readPath(const std::string& file, const RobotModel& robot, const JointGroup& group) {
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "", "cannot open the path file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(file, 0, "", std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("joint_names") || !j.contains("path")) {
    throw InputError(file, 0, "", "expected an object with \"joint_names\" and \"path\"");
  }
  const json& names = j["joint_names"];
  if (!names.is_array()) throw InputError(file, 0, "joint_names", "expected a list of joint names");
  std::vector<int> column_of(group.dof(), -1);
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (!names[c].is_string()) throw InputError(file, 0, "joint_names[" + std::to_string(c) + "]", "expected a string");
    const int g = group.indexOf(names[c].get<std::string>());
    if (g < 0) {
      throw InputError(file, 0, "joint_names[" + std::to_string(c) + "]",
                       "joint '" + names[c].get<std::string>() + "' is not in the group of " + robot.source());
    }
    if (column_of[static_cast<std::size_t>(g)] >= 0) {
      throw InputError(file, 0, "joint_names[" + std::to_string(c) + "]", "joint given twice");
    }
    column_of[static_cast<std::size_t>(g)] = static_cast<int>(c);
  }
  for (std::size_t g = 0; g < group.dof(); ++g) {
    if (column_of[g] < 0) throw InputError(file, 0, "joint_names", "missing the group joint '" + group.jointNames()[g] + "'");
  }
  const json& rows = j["path"];
  if (!rows.is_array() || rows.empty()) throw InputError(file, 0, "path", "expected a non-empty list of waypoints");
  std::vector<Eigen::VectorXd> path;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string field = "path[" + std::to_string(r) + "]";
    if (!rows[r].is_array() || rows[r].size() != names.size()) {
      throw InputError(file, 0, field, "expected " + std::to_string(names.size()) + " joint values");
    }
    Eigen::VectorXd q(static_cast<Eigen::Index>(group.dof()));
    for (std::size_t g = 0; g < group.dof(); ++g) {
      const auto c = static_cast<std::size_t>(column_of[g]);
      const json& v = rows[r][c];
      const std::string vf = field + "[" + std::to_string(c) + "]";
      if (!v.is_number()) throw InputError(file, 0, vf, "expected a number");
      const double x = v.get<double>();
      const auto e = static_cast<Eigen::Index>(g);
      if (!std::isfinite(x) || x < group.lowerLimits()[e] || x > group.upperLimits()[e]) {
        throw InputError(file, 0, vf,
                         "joint '" + group.jointNames()[g] + "' value " + std::to_string(x) + " is outside its limits [" +
                             std::to_string(group.lowerLimits()[e]) + ", " + std::to_string(group.upperLimits()[e]) + "]");
      }
      q[e] = x;
    }
    path.push_back(q);
  }
  return path;
}

}  // namespace

Runner addCost(CLI::App& app) {
  struct Args {
    std::string scene, path, model = "spheres";
    double epsilon = 0.0;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("cost", "state and segment costs along a path and its cost, as JSON");
  cmd->add_option("scenario", a->scene, "scenario or scene file (YAML)")->required();
  cmd->add_option("--path", a->path, "PATH.json: {\"joint_names\": [...], \"path\": [[...], ...]}")->required();
  cmd->add_option("--epsilon", a->epsilon, "clearance accuracy [m] (default: the scenario's, else 0.01)");
  addModelOption(cmd, a->model);
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    const World world = loadWorld(a->scene);
    const RobotModel& robot = *world.scene.robot;
    const JointGroup& group = *world.scene.group;
    const auto path = readPath(a->path, robot, group);
    const double epsilon = a->epsilon > 0 ? a->epsilon : (world.scenario ? world.scenario->planner.epsilon : 0.01);
    DistanceEngineOptions options;
    if (world.scenario) options.reference = world.scenario->reference;
    const DistanceEngine engine(robot, group, world.obstacles, world.scene.self_collision_exemptions, options);
    const SegmentClearance clearance(engine, {epsilon, modelFrom(a->model)});
    const SegmentAwareness awareness(robot, group, world.viewers, world.awareness);
    const CostEvaluator evaluator(clearance, awareness);
    const auto ws = evaluator.makeWorkspace();
    const PathCost c = evaluator.pathCost(path, *ws);
    json states = json::array(), segments = json::array();
    for (const Cost& s : c.states) states.push_back(costJson(s));
    for (const SegmentCost& s : c.segments) {
      json seg = {{"valid", s.valid}, {"self_collision", s.self_collision}, {"collision", s.clearance.collision}};
      if (s.valid) seg["cost"] = costJson(s.cost);
      if (s.clearance.obstacle >= 0) seg["obstacle"] = engine.obstacles()[static_cast<std::size_t>(s.clearance.obstacle)].name;
      segments.push_back(seg);
    }
    json out = {{"valid", c.valid}, {"states", states}, {"segments", segments}, {"epsilon", epsilon}};
    out["cost"] = pathCostJson(c, engine);
    if (!c.valid) out["first_invalid_segment"] = c.first_invalid_segment;
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
