// libFuzzer target: the command line's parse (addSubcommands and parseCommandLine, what
// main() runs before any work) on arbitrary argument lists: the input split at NUL bytes
// into at most 64 arguments after "safeplan". A parse may end with --help or one error
// line; any exception, crash or hang in CLI11 or the options' checks (finiteWithin, the
// subcommands' own) is a finding. The runners are not run: they read files and plan.
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/command_line.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kMaxArguments = 64;
  std::vector<std::string> words{"safeplan"};
  std::string word;
  for (std::size_t i = 0; i < size && words.size() <= kMaxArguments; ++i) {
    if (data[i] == 0) {
      words.push_back(word);
      word.clear();
    } else {
      word += static_cast<char>(data[i]);
    }
  }
  if (words.size() <= kMaxArguments) words.push_back(word);
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  argv.push_back(nullptr);
  const int argc = static_cast<int>(words.size());

  CLI::App app{"safeplan"};
  std::ostringstream errors;
  const auto runners = safeplan::cli::addSubcommands(app, argc, argv.data());
  std::streambuf* const out = std::cout.rdbuf(nullptr);  // --help's text, not the fuzzer's log
  safeplan::cli::parseCommandLine(app, argc, argv.data(), errors);
  std::cout.rdbuf(out);
  // The error is one line.
  const std::string e = errors.str();
  if (!e.empty() && e.find('\n') != e.size() - 1) __builtin_trap();
  return 0;
}
