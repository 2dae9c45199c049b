// safeplan import SCENE [--request REQUEST.yaml] --robot URDF [--base LINK] [--tips LINK...]
//   --out SCENARIO.yaml: a MoveIt planning scene (and motion-plan request) as a scenario
//   (issue 12; moveit_import.hpp says what is read). The scenario is loaded before it is
//   written, so that a start or goal in contact, or a joint the URDF lacks, is an error and
//   nothing is written.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/base/atomic_file.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/scenario/moveit_import.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace safeplan::cli {

Runner addImport(CLI::App& app) {
  struct Options {
    std::string scene, request, robot, base = "base", out;
    std::vector<std::string> tips;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("import", "a MoveIt planning scene (+ motion-plan request) as a scenario file");
  cmd->add_option("scene", o->scene, "moveit_msgs/PlanningScene as YAML, or MoveIt's text .scene")->required();
  cmd->add_option("--request", o->request, "moveit_msgs/MotionPlanRequest as YAML: start state, joint goal, group");
  cmd->add_option("--robot", o->robot, "the robot's URDF")->required();
  cmd->add_option("--base", o->base, "the group's base link (default: base)");
  cmd->add_option("--tips", o->tips, "the group's tip links (default: from the request's group: both_arms, right_arm, left_arm)");
  cmd->add_option("--out", o->out, "the scenario file to write (through a temporary file and a rename; '-': standard output)")->required();
  return [cmd, o]() -> int {
    if (!*cmd) return -1;
    namespace fs = std::filesystem;
    checkOutputFile(o->out, "--out", true);  // before any work (issue 13, item 14)
    const RobotModel model = RobotModel::fromUrdfFile(o->robot);
    MoveItProblem problem = readMoveItScene(o->scene, model);
    if (!o->request.empty()) readMoveItRequest(o->request, model, problem);
    std::vector<std::string> tips = o->tips;
    if (tips.empty()) tips = baxterGroupTips(problem.group);
    if (tips.empty()) {
      throw InputError("command line", 0, "--tips",
                       problem.group.empty() ? "give the group's tips (no request names a group)"
                                             : "group '" + problem.group + "' is not one of Baxter's (both_arms, right_arm, left_arm): give --tips");
    }
    // The URDF as the scenario names it: relative to the scenario's folder.
    const fs::path out_dir = fs::absolute(o->out).parent_path();
    const std::string urdf = fs::relative(fs::absolute(o->robot), out_dir).string();
    std::string text;
    try {
      text = scenarioYaml(problem, model, urdf, o->base, tips);
    } catch (const std::invalid_argument& e) {
      throw InputError(o->request.empty() ? o->scene : o->request, 0, "goal", e.what());
    }
    try {
      parseScenario(text, fs::absolute(o->out).string());  // before anything is written
    } catch (const InputError& e) {
      throw InputError(o->request.empty() ? o->scene : o->request, 0, "",
                       std::string("as a scenario it is invalid, nothing written: ") + e.what());
    }
    writeTextOutput(o->out, text, "--out");
    summaryStream(o->out) << "imported " << problem.obstacles.size() << " obstacles into " << o->out << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
