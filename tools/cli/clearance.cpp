// safeplan clearance SCENARIO --from Q --to Q [--epsilon E] [--model M]: continuous
// clearance and self-collision of the straight segment between two configurations.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/safety/clearance.hpp"
#include "safeplan/base/json.hpp"
#include "safeplan/model/configuration.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace safeplan::cli {

Runner addClearance(CLI::App& app) {
  struct Args {
    std::string scene, from, to, model = "spheres";
    double epsilon = 0.01;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("clearance", "continuous clearance of a straight joint-space segment, as JSON");
  cmd->add_option("scenario", a->scene, "scenario or scene file (YAML)")->required();
  cmd->add_option("--from", a->from, "start joint values NAME=VALUE[,...]; others are 0")->required();
  cmd->add_option("--to", a->to, "end joint values NAME=VALUE[,...]; others are 0")->required();
  cmd->add_option("--epsilon", a->epsilon, "admissible error of the estimate [m] (default 0.01)");
  addModelOption(cmd, a->model);
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    const World world = loadWorld(a->scene);
    const RobotModel& robot = *world.scene.robot;
    const JointGroup& group = *world.scene.group;
    const auto qa_all = modelConfiguration(robot, parseJointAssignments(a->from, a->scene, "--from"), "--from");
    const auto qb_all = modelConfiguration(robot, parseJointAssignments(a->to, a->scene, "--to"), "--to");
    for (Eigen::Index j = 0; j < qa_all.size(); ++j) {
      const std::string& name = robot.joints()[static_cast<std::size_t>(j)].name;
      if (group.indexOf(name) < 0 && qa_all[j] != qb_all[j]) {
        throw InputError(a->scene, 0, "--to", "joint '" + name + "' is not in the group and must keep its --from value");
      }
    }
    if (!(a->epsilon > 0.0)) throw InputError(a->scene, 0, "--epsilon", "expected a positive length in metres");
    DistanceEngineOptions options;
    options.reference = qa_all;
    const DistanceEngine engine(robot, group, world.obstacles, world.scene.self_collision_exemptions, options);
    const auto model = modelFrom(a->model);
    const SegmentClearance clearance(engine, {a->epsilon, model});
    const auto ws = clearance.makeWorkspace();
    const Eigen::VectorXd qa = groupConfiguration(group, qa_all), qb = groupConfiguration(group, qb_all);
    const ClearanceResult r = clearance.evaluate(qa.data(), qb.data(), *ws);
    const bool self_free = clearance.selfCollisionFree(qa.data(), qb.data(), *ws);
    json out = {{"model", distanceModelName(model)},
                {"epsilon", a->epsilon},
                {"collision", r.collision || !self_free},
                {"obstacle_collision", r.collision},
                {"self_collision", !self_free},
                {"clearance", finiteOrNull(r.clearance)},
                {"weighted_clearance", finiteOrNull(r.weighted_clearance)},
                {"weight", r.weight},
                {"link", r.link_slot.valid() ? json(engine.linkName(r.link_slot)) : json(nullptr)},
                {"obstacle", r.obstacle >= 0 ? json(engine.obstacles()[static_cast<std::size_t>(r.obstacle)].name) : json(nullptr)},
                {"evaluations", r.evaluations}};
    std::cout << jsonText(out, 2) << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
