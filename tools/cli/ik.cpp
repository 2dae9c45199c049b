// safeplan ik SCENE --link LINK --position X,Y,Z [--rpy R,P,Y] [...]: free configurations of
// the scene's group that put LINK at a pose (root frame), best clearance first, as JSON. How
// the shipped scenarios' start and goal configurations are chosen (scenarios/README.md):
// inverse kinematics from many random starts, the free solutions kept, ranked by the weighted
// clearance of the exact model (Eq. 4, the value the cost uses at a state).
#include <algorithm>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/base/json.hpp"
#include "safeplan/geometry/rpy.hpp"
#include "safeplan/model/configuration.hpp"
#include "safeplan/model/inverse_kinematics.hpp"
#include "safeplan/safety/clearance.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace safeplan::cli {
namespace {

Eigen::Vector3d threeNumbers(const std::vector<double>& v, const std::string& scene, const std::string& option) {
  if (v.size() != 3) throw InputError(scene, 0, option, "expected three numbers X,Y,Z");
  for (double x : v) {
    if (!std::isfinite(x)) throw InputError(scene, 0, option, "expected finite numbers");
  }
  return {v[0], v[1], v[2]};
}

}  // namespace

Runner addIk(CLI::App& app) {
  struct Args {
    std::string scene, link, q;
    std::vector<double> position, rpy;
    double position_tolerance = PoseGoal{}.position_tolerance, orientation_tolerance = PoseGoal{}.orientation_tolerance;
    int attempts = 50, keep = 5;
    unsigned seed = 1;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("ik", "free configurations reaching a link pose, best clearance first, as JSON");
  cmd->add_option("scene", a->scene, "scene or scenario file (YAML): the robot, its group and the obstacles")->required();
  cmd->add_option("--link", a->link, "the link to place (e.g. right_gripper)")->required();
  cmd->add_option("--position", a->position, "X,Y,Z [m], root frame")->delimiter(',')->required();
  cmd->add_option("--rpy", a->rpy, "R,P,Y [rad], root frame (default: any orientation)")->delimiter(',');
  cmd->add_option("--position-tolerance", a->position_tolerance, "[m] (default 0.005)");
  cmd->add_option("--orientation-tolerance", a->orientation_tolerance, "[rad] (default 0.05; ignored without --rpy)");
  cmd->add_option("--attempts", a->attempts, "IK searches, each from its own random starts (default 50)")->check(CLI::Range(1, 100000));
  cmd->add_option("--keep", a->keep, "how many solutions to print (default 5)")->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", a->seed, "seed of the first search (default 1)");
  cmd->add_option("--q", a->q, "values of the joints outside the group NAME=VALUE,... (others 0)");
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    const World world = loadWorld(a->scene);
    const RobotModel& robot = *world.scene.robot;
    const JointGroup& group = *world.scene.group;
    PoseGoal goal;
    goal.tip_link = robot.linkIndex(a->link);
    if (goal.tip_link < 0 || !group.moves(goal.tip_link)) {
      throw InputError(a->scene, 0, "--link", "'" + a->link + "' is not a link the group moves");
    }
    goal.root_T_tip.translation() = threeNumbers(a->position, a->scene, "--position");
    if (!a->rpy.empty()) {
      goal.root_T_tip.linear() = rotationFromRpy(threeNumbers(a->rpy, a->scene, "--rpy"));
      goal.orientation_tolerance = a->orientation_tolerance;
    } else {
      goal.orientation_tolerance = M_PI;  // any orientation
    }
    if (!(a->position_tolerance > 0.0)) throw InputError(a->scene, 0, "--position-tolerance", "expected a positive length in metres");
    goal.position_tolerance = a->position_tolerance;

    DistanceEngineOptions options;
    options.reference = modelConfiguration(robot, parseJointAssignments(a->q, a->scene, "--q"), "--q");
    const DistanceEngine engine(robot, group, world.obstacles, world.scene.self_collision_exemptions, options);
    const SegmentClearance clearance(engine, {0.01, DistanceModel::Exact});
    const auto ws = clearance.makeWorkspace();
    const auto dws = engine.makeWorkspace();
    GroupKinematics fk(robot, group, options.reference);
    struct Found {
      Eigen::VectorXd q;
      ClearanceResult c;
    };
    std::vector<Found> found;
    for (int i = 0; i < a->attempts; ++i) {
      IkOptions ik;
      ik.seed = a->seed + static_cast<unsigned>(i);
      const auto q = solveIk(goal, fk, nullptr, ik);
      if (!q || engine.selfCollision(q->data(), *dws)) continue;
      const ClearanceResult c = clearance.evaluate(q->data(), q->data(), *ws);
      if (c.collision) continue;
      const bool seen = std::any_of(found.begin(), found.end(), [&](const Found& f) { return (f.q - *q).norm() < 1e-3; });
      if (!seen) found.push_back({*q, c});
    }
    std::sort(found.begin(), found.end(), [](const Found& x, const Found& y) { return x.c.weighted_clearance > y.c.weighted_clearance; });
    json solutions = json::array();
    for (std::size_t k = 0; k < found.size() && k < static_cast<std::size_t>(a->keep); ++k) {
      json joints = json::object();
      for (std::size_t j = 0; j < group.dof(); ++j) joints[group.jointNames()[j]] = found[k].q[static_cast<Eigen::Index>(j)];
      const Found& f = found[k];
      solutions.push_back({{"joints", joints},
                           {"weighted_clearance", finiteOrNull(f.c.weighted_clearance)},
                           {"clearance", finiteOrNull(f.c.clearance)},
                           {"nearest", f.c.link_slot.valid() ? json{engine.linkName(f.c.link_slot), engine.obstacles()[static_cast<std::size_t>(f.c.obstacle)].name} : json(nullptr)}});
    }
    std::cout << jsonText(json{{"link", a->link}, {"free_solutions", found.size()}, {"solutions", solutions}}, 1) << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
