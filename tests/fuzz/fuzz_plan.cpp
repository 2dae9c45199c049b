// libFuzzer target: the PLAN.json / PATH.json reader (parsePlan) for Baxter's right arm.
#include "fuzz_support.hpp"
#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/ompl/plan_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const safeplan::RobotModel model =
      safeplan::RobotModel::fromUrdfFile(std::string(SAFEPLAN_SOURCE_DIR) + "/scenarios/robots/baxter/baxter.urdf");
  static const safeplan::JointGroup group(model, "base", {"right_gripper"});
  return safeplan::fuzz::expectOnlyInputErrors(
      [&] { safeplan::parsePlan(safeplan::fuzz::text(data, size), "fuzz.json", group); });
}
