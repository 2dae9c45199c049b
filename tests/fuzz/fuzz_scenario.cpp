// libFuzzer target: the scenario reader (parseScenario: scene, robot, people, settings, the
// start and goal checks) on arbitrary bytes, as if the file stood in scenarios/.
#include "fuzz_support.hpp"
#include "safeplan/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string source = std::string(SAFEPLAN_SOURCE_DIR) + "/scenarios/fuzz.yaml";
  return safeplan::fuzz::expectOnlyInputErrors(
      [&] { safeplan::parseScenario(safeplan::fuzz::text(data, size), source); });
}
