#pragma once
// Running a batch (issue 11): the runs of a shard not yet in results.db, in worker
// processes, each committed as it ends; then results.log. What `safeplan batch` does.
#include <cstddef>
#include <iosfwd>
#include <string>

#include "safeplan/batch/batch_file.hpp"

namespace safeplan::batch {

struct BatchOptions {
  std::string out_dir;
  int workers = 0;          ///< 0: cores / threads per run, at least 1
  std::size_t shard = 1;    ///< I of --shard I/N, 1-based
  std::size_t shards = 1;   ///< N
  bool fresh = false;       ///< start results.db over when it holds another batch
  enum class Output { Progress, Lines, Quiet };
  Output output = Output::Lines;  ///< a progress line (terminals), a line per run, or nothing
};

struct BatchSummary {
  std::size_t shard_runs = 0;      ///< runs of this shard
  std::size_t already = 0;         ///< committed before this call
  std::size_t completed = 0;       ///< committed by this call, failed ones included
  std::size_t failed = 0;          ///< of those, failed (status 'failed')
  std::size_t failed_total = 0;    ///< failed runs of the shard in results.db
  bool interrupted = false;        ///< SIGINT/SIGTERM stopped it
  double elapsed = 0.0;            ///< [s]
};

/// Throws InputError for a results folder it cannot use (another batch's, locked by
/// another process, not a regular file).
BatchSummary runBatch(const BatchSpec& batch, const BatchOptions& options, std::ostream& out);

/// The worker count of BatchOptions::workers == 0.
int defaultWorkers(const BatchSpec& batch);

}  // namespace safeplan::batch
