// safeplan fk ROBOT.urdf --q NAME=VALUE,...: every link's pose in the URDF root frame.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/model/configuration.hpp"
#include "safeplan/base/json.hpp"
#include "safeplan/model/robot_model.hpp"

namespace safeplan::cli {

Runner addFk(CLI::App& app) {
  auto urdf = std::make_shared<std::string>();
  auto q = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("fk", "forward kinematics of every link of a URDF, as JSON");
  cmd->add_option("urdf", *urdf, "URDF file")->required();
  cmd->add_option("--q", *q, "joint values NAME=VALUE[,NAME=VALUE...] (rad or m); others are 0");
  return [cmd, urdf, q]() -> int {
    if (!*cmd) return -1;
    const auto model = RobotModel::fromUrdfFile(*urdf);
    const auto values = modelConfiguration(model, parseJointAssignments(*q, *urdf, "--q"), "--q");
    std::vector<Eigen::Isometry3d> poses;
    model.computeLinkPoses(values, poses);
    json links = json::object();
    for (std::size_t i = 0; i < model.links().size(); ++i) {
      links[model.links()[i].name] = {{"position", vec3(poses[i].translation())}, {"quaternion", quat(poses[i].linear())}};
    }
    std::cout << jsonText(json{{"frame", model.rootLink()}, {"links", links}}, 2) << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
