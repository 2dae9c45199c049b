// libFuzzer target: the URDF reader (RobotModel::fromUrdfString) on arbitrary bytes.
#include "fuzz_support.hpp"
#include "safeplan/model/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Meshes named by relative paths resolve against the shipped robots' folder, so that the
  // seed URDFs load whole.
  static const std::string source = std::string(SAFEPLAN_SOURCE_DIR) + "/scenarios/robots/baxter/fuzz.urdf";
  return safeplan::fuzz::expectOnlyInputErrors(
      [&] { safeplan::RobotModel::fromUrdfString(safeplan::fuzz::text(data, size), source); });
}
