#pragma once
// One function per subcommand; each registers its options and returns the runner.
#include <CLI/CLI.hpp>

#include <functional>

namespace safeplan::cli {

using Runner = std::function<int()>;

Runner addFk(CLI::App& app);
Runner addDistance(CLI::App& app);
Runner addClearance(CLI::App& app);
Runner addCost(CLI::App& app);
Runner addAwarenessGrid(CLI::App& app);
Runner addSimulate(CLI::App& app);
Runner addRender(CLI::App& app);
Runner addPlan(CLI::App& app);
Runner addBatch(CLI::App& app);
Runner addImport(CLI::App& app);
Runner addHull(CLI::App& app);
Runner addSelfPairs(CLI::App& app);
Runner addIk(CLI::App& app);

}  // namespace safeplan::cli
