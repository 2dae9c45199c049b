// safeplan: the command-line tool. A thin layer over the library: each subcommand (one file
// under cli/) parses its arguments, calls the library and prints JSON.
// Exit status: 0 success, 2 bad input (one line on stderr naming the file and the field),
// 1 an internal error (one line on stderr); subcommands may add their own (plan: 3 unsolved).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "safeplan/base/error.hpp"

int main(int argc, char** argv) {
  using namespace safeplan::cli;
  CLI::App app{"safeplan: safe motion planning for collaborative robots"};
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
  // of a plan process's way to planning (issue 11: within 30 ms of exec). Anything else first
  // (--help, a misspelt name) gets them all, so that help and errors list every subcommand.
  std::vector<Runner> runners;
  for (const Subcommand& c : kSubcommands) {
    if (argc > 1 && std::string_view(argv[1]) == c.name) runners.push_back(c.add(app));
  }
  if (runners.empty()) {
    for (const Subcommand& c : kSubcommands) runners.push_back(c.add(app));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print as CLI11 writes them; a parse error is one line like every
    // other bad input, without CLI11's second "Run with --help" line (issue 13, item 18).
    if (e.get_exit_code() == 0) return app.exit(e) == 0 ? kExitOk : kExitBadInput;
    std::cerr << "error: command line: " << safeplan::printableLine(e.what()) << "\n";
    return kExitBadInput;
  }
  try {
    for (const Runner& run : runners) {
      const int status = run();
      if (status >= 0) return status;
    }
  } catch (const safeplan::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const safeplan::SettingError& e) {
    // The library names settings as it knows them; here they are options (time -> --time).
    std::string option = e.setting();
    std::replace(option.begin(), option.end(), '_', '-');
    std::cerr << "error: command line: --" << safeplan::printableLine(option) << ": " << safeplan::printableLine(e.problem())
              << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    // A library precondition on a value the input gave (e.g. a shape's size).
    std::cerr << "error: " << safeplan::printableLine(e.what()) << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    // Not the input's fault: reported, never passed off as a result.
    std::cerr << "error: internal: " << safeplan::printableLine(e.what()) << "\n";
    return kExitInternal;
  }
  return kExitBadInput;
}
