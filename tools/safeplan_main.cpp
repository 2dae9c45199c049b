// safeplan: the command-line tool. A thin layer over the library: each subcommand (one file
// under cli/) parses its arguments, calls the library and prints JSON.
// Exit status: 0 success, 2 bad input (one line on stderr naming the file and the field),
// 1 an internal error (one line on stderr); subcommands may add their own (plan: 3 unsolved).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <stdexcept>
#include <string>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "safeplan/base/error.hpp"

int main(int argc, char** argv) {
  using namespace safeplan::cli;
  CLI::App app{"safeplan: safe motion planning for collaborative robots"};
  app.require_subcommand(1);
  const std::vector<Runner> runners = {addFk(app), addDistance(app), addClearance(app), addCost(app),
                                       addAwarenessGrid(app), addPlan(app), addSimulate(app), addRender(app),
                                       addBatch(app)};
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
  } catch (const safeplan::SettingError& e) {
    // The library names settings as it knows them; here they are options (time -> --time).
    std::string option = e.setting();
    std::replace(option.begin(), option.end(), '_', '-');
    std::cerr << "error: command line: --" << option << ": " << e.problem() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    // A library precondition on a value the input gave (e.g. a shape's size).
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    // Not the input's fault: reported, never passed off as a result.
    std::cerr << "error: internal: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitBadInput;
}
