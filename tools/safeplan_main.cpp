// safeplan: the command-line tool. A thin layer over the library: each subcommand (one file
// under cli/) parses its arguments, calls the library and prints JSON.
// Exit status: 0 success, 2 bad input (one line on stderr naming the file and the field),
// 1 an internal error (one line on stderr); subcommands may add their own (plan: 3 unsolved).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/command_line.hpp"
#include "cli/common.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/base/interrupt_cleanup.hpp"

int main(int argc, char** argv) {
  using namespace safeplan::cli;
  CLI::App app{"safeplan: safe motion planning for collaborative robots"};
  // SIGINT and SIGTERM remove the temporaries and children of the outputs under way (issue
  // 13, item 15); the batch runner handles them itself (it stops its workers and says how
  // to go on). `batch replay` and `batch merge` start no workers: theirs is the clean-up.
  const auto arg = [&](int i) { return argc > i ? std::string(argv[i]) : std::string(); };
  if (arg(1) != "batch" || arg(2) == "replay" || arg(2) == "merge") safeplan::installInterruptCleanup();
  const std::vector<Runner> runners = addSubcommands(app, argc, argv);
  if (const int status = parseCommandLine(app, argc, argv, std::cerr); status >= 0) return status;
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
