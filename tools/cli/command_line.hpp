#pragma once
// The tool's command line: its subcommands set up on a CLI11 app, and the parse. main()
// runs what the parse chose; the fuzz target fuzz_cli (issue 13) parses arbitrary argument
// lists through the same two functions.
#include <CLI/CLI.hpp>

#include <vector>

#include "commands.hpp"

namespace safeplan::cli {

/// Sets up on `app` the subcommand `argv[1]` names, or every one when it names none (so that
/// --help and the error for a misspelt name list them all), and returns their runners.
std::vector<Runner> addSubcommands(CLI::App& app, int argc, const char* const* argv);

/// Parses the arguments. Returns -1 to go on and run, or the exit status when the parse
/// ends the process: kExitOk after --help (printed on standard output), kExitBadInput after
/// one line on `errors` for an option CLI11 or its checks refuse.
int parseCommandLine(CLI::App& app, int argc, const char* const* argv, std::ostream& errors);

}  // namespace safeplan::cli
