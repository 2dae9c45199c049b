#pragma once
// `safeplan batch replay DIR RUN --out RUNDIR` (issue 11): one run of a results folder run
// again from what results.db keeps (the exact scenario it used, its configuration and
// seed), writing RUNDIR/scenario.yaml, PLAN.json, SIM.json (when the batch simulates) and,
// on request, the frames.
#include <cstddef>
#include <string>

namespace safeplan::batch {

struct ReplayResult {
  std::string status;         ///< as the replay ended: solved, unsolved, invalid start, ...
  bool same_outcome = false;  ///< the outcome equals the one results.db holds
};

/// Throws InputError when DIR is not a results folder or has no such run, or RUNDIR
/// cannot be written.
ReplayResult replayRun(const std::string& dir, std::size_t run, const std::string& out_dir, bool frames);

}  // namespace safeplan::batch
