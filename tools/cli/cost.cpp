// safeplan cost SCENARIO --path PATH.json: the state and segment costs along a path and the
// path's cost, both layers (paper Eq. 3, 4, 7).
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/base/json.hpp"
#include "safeplan/safety/path_cost.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/ompl/plan_file.hpp"

namespace safeplan::cli {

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
    // The same reader as the simulation's (PLAN.json is a PATH.json with more keys).
    const auto path = readPlanFile(a->path, group).path;
    const double epsilon = a->epsilon > 0 ? a->epsilon : (world.scenario ? world.scenario->planner.epsilon : 0.01);
    const DistanceEngine& engine = *world.engine;  // the one the file's loading built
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
    out["tips"] = group.tipLinks();  // the end effectors: every awareness here is the worst over them
    out["cost"] = pathCostJson(c, engine);
    if (!c.valid) out["first_invalid_segment"] = c.first_invalid_segment;
    std::cout << jsonText(out, 2) << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
