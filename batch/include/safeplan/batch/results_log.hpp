#pragma once
// results.log: a batch's runs in OMPL's benchmark log format (the format of
// ompl::tools::Benchmark::saveResultsToStream, parsed by OMPL's ompl_benchmark_statistics.py
// into the same tables as results.db). The one writer of the format; it reads results.db.
#include <cstddef>
#include <string>
#include <vector>

#include "safeplan/batch/batch_file.hpp"

namespace safeplan::batch {

class ResultsDb;

/// The "common properties" of a planner configuration, one "name = value" each.
std::vector<std::string> plannerProperties(const BatchSpec& batch, std::size_t scenario, std::size_t configuration);
/// plannerConfigs.settings as OMPL's parser stores it from those lines (each line, its
/// newline and ';').
std::string plannerSettingsText(const BatchSpec& batch, std::size_t scenario, std::size_t configuration);

/// Writes `db`'s runs to `path` in OMPL's log format, whole or not at all.
void writeResultsLog(const ResultsDb& db, const std::string& path);

}  // namespace safeplan::batch
