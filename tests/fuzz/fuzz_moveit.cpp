// libFuzzer target: the MoveIt import (readMoveItScene, readMoveItRequest, scenarioYaml and
// the scenario reader on what it made) for Baxter. The first byte of an input picks the
// format of the rest: '0' a PlanningScene in YAML, '1' the text .scene format, '2' a
// MotionPlanRequest in YAML (other bytes: their value modulo 3). The readers take a path, so
// the rest is written to a file in this process's own temporary folder first.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "fuzz_support.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/scenario/moveit_import.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace {

const std::string& folder() {
  static const std::string path = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "fuzz_moveit.XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) std::abort();
    return pattern;
  }();
  return path;
}

std::string writeInput(const std::string& name, const std::string& text) {
  const std::string path = folder() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const std::string urdf = std::string(SAFEPLAN_SOURCE_DIR) + "/scenarios/robots/baxter/baxter.urdf";
  static const safeplan::RobotModel model = safeplan::RobotModel::fromUrdfFile(urdf);
  const int format = data[0] % 3;
  const std::string text = safeplan::fuzz::text(data + 1, size - 1);
  return safeplan::fuzz::expectOnlyInputErrors([&] {
    safeplan::MoveItProblem problem;
    if (format == 2) {
      safeplan::readMoveItRequest(writeInput("request.yaml", text), model, problem);
    } else {
      problem = safeplan::readMoveItScene(writeInput(format == 0 ? "scene.yaml" : "scene.scene", text), model);
    }
    // What `safeplan import` does next: the group's tips, the scenario text, and the scenario
    // reader on it (as if written beside the URDF).
    std::vector<std::string> tips = safeplan::baxterGroupTips(problem.group);
    if (tips.empty()) tips = {"right_gripper"};
    const std::string yaml = safeplan::scenarioYaml(problem, model, "baxter.urdf", "base", tips);
    safeplan::parseScenario(yaml, std::string(SAFEPLAN_SOURCE_DIR) + "/scenarios/robots/baxter/fuzz.yaml");
  });
}
