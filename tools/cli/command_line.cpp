#include "command_line.hpp"

#include <ostream>
#include <string_view>

#include "common.hpp"
#include "safeplan/base/error.hpp"

namespace safeplan::cli {

std::vector<Runner> addSubcommands(CLI::App& app, int argc, const char* const* argv) {
  app.require_subcommand(1);
  struct Subcommand {
    const char* name;
    Runner (*add)(CLI::App&);
  };
  static constexpr Subcommand kSubcommands[] = {
      {"fk", addFk},     {"distance", addDistance}, {"clearance", addClearance}, {"cost", addCost},
      {"awareness-grid", addAwarenessGrid},         {"plan", addPlan},           {"simulate", addSimulate},
      {"render", addRender},                        {"batch", addBatch},         {"import", addImport},
      {"hull", addHull},                            {"self-pairs", addSelfPairs},
      {"ik", addIk}};
  // Only the subcommand named first is set up: CLI11's set-up of all of them was a twentieth
  // of a plan process's way to planning (issue 11: within 30 ms of exec).
  std::vector<Runner> runners;
  for (const Subcommand& c : kSubcommands) {
    if (argc > 1 && std::string_view(argv[1]) == c.name) runners.push_back(c.add(app));
  }
  if (runners.empty()) {
    for (const Subcommand& c : kSubcommands) runners.push_back(c.add(app));
  }
  return runners;
}

int parseCommandLine(CLI::App& app, int argc, const char* const* argv, std::ostream& errors) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print as CLI11 writes them; a parse error is one line like every
    // other bad input, without CLI11's second "Run with --help" line (issue 13, item 18).
    if (e.get_exit_code() == 0) return app.exit(e) == 0 ? kExitOk : kExitBadInput;
    errors << "error: command line: " << printableLine(e.what()) << "\n";
    return kExitBadInput;
  }
  return -1;
}

}  // namespace safeplan::cli
