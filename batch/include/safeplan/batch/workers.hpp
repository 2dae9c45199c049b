#pragma once
// Worker processes for a batch (issue 11). The parent hands out run numbers and receives
// records; each worker runs one run at a time in its own process, so a crash (signal,
// abort, an exception escaping) ends only that run, which the parent records as failed,
// and a new worker takes its place. Workers die with the parent (PR_SET_PDEATHSIG) and
// ignore SIGINT and SIGTERM, which the parent handles by stopping them.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace safeplan::batch {

struct WorkerOptions {
  int workers = 1;
  double timeout = 600.0;  ///< [s] a run taking longer is killed and fails
};

/// What the parent learns about one run.
struct RunReport {
  std::size_t run = 0;
  bool finished = false;  ///< the worker sent a result (`message`); else `failure` says why
  std::string message;
  std::string failure;
  int worker = 0;         ///< the worker's process id
};

/// Runs `work(run)` for every run of `runs` in worker processes and calls `done` in the
/// parent for each, in the order they end. Returns false when SIGINT or SIGTERM stopped
/// it (the runs in flight are then not reported). `work` runs in a child process: it must
/// not touch the parent's open database.
bool runInWorkers(const std::vector<std::size_t>& runs, const WorkerOptions& options,
                  const std::function<std::string(std::size_t)>& work,
                  const std::function<void(const RunReport&)>& done);

}  // namespace safeplan::batch
