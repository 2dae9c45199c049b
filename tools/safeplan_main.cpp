// safeplan: the command-line tool. A thin layer over the library: each subcommand (one file
// under cli/) parses its arguments, calls the library and prints JSON.
// Exit status: 0 success, 2 bad input (one line on stderr naming the file and the field).
#include <CLI/CLI.hpp>

#include <iostream>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "safeplan/error.hpp"

int main(int argc, char** argv) {
  using namespace safeplan::cli;
  CLI::App app{"safeplan: safe motion planning for collaborative robots"};
  app.require_subcommand(1);
  const std::vector<Runner> runners = {addFk(app), addDistance(app), addClearance(app), addCost(app),
                                       addAwarenessGrid(app), addPlan(app), addSimulate(app), addRender(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    for (const Runner& run : runners) {
      const int status = run();
      if (status >= 0) return status;
    }
  } catch (const safeplan::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitBadInput;
}
