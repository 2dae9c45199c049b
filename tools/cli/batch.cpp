// safeplan batch BATCH.yaml --out DIR [--workers N] [--shard I/N] [--fresh] [--quiet]
// safeplan batch merge DIR1 DIR2 ... --out DIR
// safeplan batch replay DIR RUN --out RUNDIR [--frames]
// Scenario batches (issue 11, batch/README.md): the runs of a batch file in worker
// processes, committed to DIR/results.db one transaction per run, then DIR/results.log.
// Exit status: 0 every run completed (solved or not), 1 some failed, 2 bad input.
#include <cstdio>
#include <iostream>
#include <memory>

#include <unistd.h>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/batch/batch_file.hpp"
#include "safeplan/batch/batch_runner.hpp"
#include "safeplan/batch/replay.hpp"
#include "safeplan/batch/results_db.hpp"

namespace safeplan::cli {
namespace {

constexpr int kExitSomeFailed = 1;

std::pair<std::size_t, std::size_t> parseShard(const std::string& text) {
  std::size_t i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%zu%c%zu%c", &i, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || i < 1 || i > n) {
    throw InputError("command line", 0, "--shard", "expected I/N with 1 <= I <= N, got '" + text + "'");
  }
  return {i, n};
}

}  // namespace

Runner addBatch(CLI::App& app) {
  struct Args {
    std::string file, out, shard = "1/1";
    int workers = 0;
    bool fresh = false, quiet = false;
    std::vector<std::string> merge_dirs;
    std::string merge_out;
    std::string replay_dir, replay_out;
    std::size_t replay_run = 0;
    bool replay_frames = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("batch", "run a batch of plan (+ simulate) runs into DIR/results.db");
  cmd->add_option("batch", a->file, "batch file (YAML)");
  cmd->add_option("--out", a->out, "results folder");
  cmd->add_option("--workers", a->workers, "worker processes (default: cores / threads per run)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--shard", a->shard, "I/N: only the runs with (run - 1) mod N = I - 1");
  cmd->add_flag("--fresh", a->fresh, "start DIR/results.db over when it holds another batch");
  cmd->add_flag("--quiet", a->quiet, "no progress output");
  auto* merge = cmd->add_subcommand("merge", "merge the results folders of shards of one batch");
  merge->add_option("dirs", a->merge_dirs, "results folders")->required();
  merge->add_option("--out", a->merge_out, "merged results folder")->required();
  auto* replay = cmd->add_subcommand("replay", "write one run's scenario, PLAN.json and SIM.json again");
  replay->add_option("dir", a->replay_dir, "results folder")->required();
  replay->add_option("run", a->replay_run, "run number")->required();
  replay->add_option("--out", a->replay_out, "folder for scenario.yaml, PLAN.json, SIM.json")->required();
  replay->add_flag("--frames", a->replay_frames, "render the run's frames too (RUNDIR/frames)");
  return [=]() -> int {
    if (!*cmd) return -1;
    if (*merge) {
      const std::size_t n = batch::mergeResults(a->merge_dirs, a->merge_out);
      std::cout << "merged " << n << " runs into " << a->merge_out << "\n";
      return kExitOk;
    }
    if (*replay) {
      const batch::ReplayResult r = batch::replayRun(a->replay_dir, a->replay_run, a->replay_out, a->replay_frames);
      std::cout << "run " << a->replay_run << ": " << r.status << "; wrote " << a->replay_out << " ("
                << (r.same_outcome ? "the same outcome as in the batch"
                                   : "another outcome than in the batch: the run depends on timing (a time budget or "
                                     "several threads)")
                << ")\n";
      return kExitOk;
    }
    if (a->file.empty()) throw InputError("command line", 0, "batch", "expected a batch file (or merge, replay)");
    if (a->out.empty()) throw InputError("command line", 0, "--out", "expected the results folder");
    const batch::BatchSpec spec = batch::loadBatchFile(a->file);
    batch::BatchOptions options;
    options.out_dir = a->out;
    options.workers = a->workers;
    std::tie(options.shard, options.shards) = parseShard(a->shard);
    options.fresh = a->fresh;
    options.output = a->quiet ? batch::BatchOptions::Output::Quiet
                     : ::isatty(STDOUT_FILENO) ? batch::BatchOptions::Output::Progress
                                               : batch::BatchOptions::Output::Lines;
    const batch::BatchSummary s = batch::runBatch(spec, options, std::cout);
    if (s.interrupted) {
      std::cerr << "interrupted: " << s.already + s.completed << " of " << s.shard_runs
                << " runs are in " << a->out << "/results.db; run the same command again to finish\n";
      return 130;
    }
    if (!a->quiet) {
      std::cout << spec.name << ": " << s.shard_runs << " runs (" << s.already << " already done), " << s.failed_total
                << " failed, " << s.elapsed << " s; wrote " << a->out << "/results.db and results.log\n";
    }
    return s.failed_total > 0 ? kExitSomeFailed : kExitOk;
  };
}

}  // namespace safeplan::cli
