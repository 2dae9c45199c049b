// safeplan distance SCENE --q ... [--model spheres|exact]: link-obstacle distances.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/model/configuration.hpp"
#include "safeplan/base/json.hpp"
#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace safeplan::cli {

Runner addDistance(CLI::App& app) {
  struct Args {
    std::string scene, q, model = "spheres";
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("distance", "link-obstacle distances and self-collision, as JSON");
  cmd->add_option("scene", a->scene, "scene or scenario file (YAML)")->required();
  cmd->add_option("--q", a->q, "joint values NAME=VALUE[,NAME=VALUE...]; others are 0");
  addModelOption(cmd, a->model);
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    const World world = loadWorld(a->scene);
    const RobotModel& robot = *world.scene.robot;
    const auto values = modelConfiguration(robot, parseJointAssignments(a->q, a->scene, "--q"), "--q");
    DistanceEngineOptions options;
    options.reference = values;  // joints outside the group keep the values given
    const DistanceEngine engine(robot, *world.scene.group, world.obstacles, world.scene.self_collision_exemptions, options);
    const auto ws = engine.makeWorkspace();
    DistanceReport report;
    const Eigen::VectorXd q = groupConfiguration(*world.scene.group, values);
    const auto model = modelFrom(a->model);
    engine.evaluate(q.data(), model, *ws, report);

    const auto& links = robot.links();
    json pairs = json::array();
    for (std::size_t s = 0; s < engine.linkSlots().size(); ++s) {
      for (std::size_t o = 0; o < engine.obstacles().size(); ++o) {
        pairs.push_back({{"link", engine.linkName(LinkSlot{static_cast<int>(s)})},
                         {"obstacle", engine.obstacles()[o].name},
                         {"distance", report.distance(s, o)},
                         {"in_collision", report.distance(s, o) <= 0.0}});
      }
    }
    json closest = nullptr;
    if (report.closest_link_slot.valid()) {
      closest = {{"link", engine.linkName(report.closest_link_slot)},
                 {"obstacle", engine.obstacles()[static_cast<std::size_t>(report.closest_obstacle)].name}};
    }
    json out = {{"model", distanceModelName(model)}, {"min_distance", finiteOrNull(report.min_distance)},
                {"closest", closest},                {"pairs", pairs},
                {"self_collision", report.self_collision}, {"in_collision", report.in_collision}};
    if (report.self_collision) {
      out["self_collision_pair"] = {links[static_cast<std::size_t>(report.self_collision_pair.first)].name,
                                    links[static_cast<std::size_t>(report.self_collision_pair.second)].name};
    }
    std::cout << jsonText(out, 2) << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
