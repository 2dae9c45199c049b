#pragma once
// Running another program (ffmpeg for a run's video) so that it never outlives this process
// (issue 13, item 15) and its messages do not mix with the tool's one line (item 17).
#include <optional>
#include <string>
#include <vector>

namespace safeplan {

/// The program's path: `name` itself when it holds a '/', else the first executable
/// PATH/name; nullopt when there is none.
std::optional<std::string> findProgram(const std::string& name);

struct ProgramResult {
  int status = -1;          ///< the exit status; -1 when it could not start or a signal ended it
  std::string last_line;    ///< the last non-empty line it wrote on stdout or stderr
};

/// Runs `args[0]` (found by findProgram) with its arguments, no shell, and waits for it. Its
/// stdout and stderr go to `log` (a file made or emptied). The child gets SIGKILL when this
/// process dies (PR_SET_PDEATHSIG; also when the calling thread ends first, so call it from
/// the thread that waits), starts with no signal blocked, and is registered for the
/// SIGINT/SIGTERM clean-up (interrupt_cleanup.hpp) while it runs.
ProgramResult runProgram(const std::vector<std::string>& args, const std::string& log);

}  // namespace safeplan
