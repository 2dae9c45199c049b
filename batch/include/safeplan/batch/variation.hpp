#pragma once
// A run's scenario (issue 11): the scenario file with the batch's variations drawn from the
// run's seed applied, and the run's planner seed, threads and time written into it, as the
// text of a scenario file. The same text is what the run loads, what results.db keeps and
// what `safeplan batch replay` writes, so a run can always be repeated from it.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "safeplan/batch/batch_file.hpp"

namespace safeplan::batch {

struct VariedScenario {
  std::string yaml;     ///< a complete scenario file (robot.urdf made absolute)
  nlohmann::json drawn; ///< what was drawn: [{"human": NAME, "feet": [x, y], ...}, ...]
};

/// The scenario `key.scenario` of `batch` for run `key`. The draws depend only on the
/// sample's seed (key.seed), never on the configuration, so every configuration of a sample
/// meets the same scenario (paired comparisons).
VariedScenario varyScenario(const BatchSpec& batch, const RunKey& key);

}  // namespace safeplan::batch
