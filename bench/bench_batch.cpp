// The batch's own overhead (issue 11): everything `safeplan batch` does besides planning
// and simulating — loading and varying each run's scenario, the worker process and its
// messages, the database commits, the results log — on scenarios/batches/smoke.yaml with
// one worker. Target: at most 2 % of the batch's wall time and at most 20 ms per run.
//   overhead = batch wall time - sum over runs of (plan() wall time + simulation wall time)
// (the simulation's time includes rendering the frames of the runs that have them).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>

#include <sqlite3.h>
#include <unistd.h>

#include "safeplan/batch/batch_file.hpp"
#include "safeplan/batch/batch_runner.hpp"

namespace {

using namespace safeplan;

double sumOf(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  double v = 0.0;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW) {
      v = sqlite3_column_double(s, 0);
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return v;
}

void BM_SmokeBatchOverhead(benchmark::State& state) {
  const batch::BatchSpec spec = batch::loadBatchFile(std::string(SAFEPLAN_SOURCE_DIR) + "/scenarios/batches/smoke.yaml");
  const std::string dir = (std::filesystem::temp_directory_path() / ("safeplan-bench-batch-" + std::to_string(::getpid()))).string();
  double overhead = 0.0, wall = 0.0, runs = 0.0;
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    batch::BatchOptions options;
    options.out_dir = dir;
    options.workers = 1;
    options.output = batch::BatchOptions::Output::Quiet;
    std::ostringstream sink;
    const auto t0 = std::chrono::steady_clock::now();
    const batch::BatchSummary s = batch::runBatch(spec, options, sink);
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string db = dir + "/results.db";
    const double work = sumOf(db, "SELECT sum(coalesce(plan_wall_time, 0) + coalesce(sim_wall_time, 0)) FROM runs");
    wall += w;
    overhead += w - work;
    runs += static_cast<double>(s.completed);
    state.SetIterationTime(w);
  }
  std::filesystem::remove_all(dir);
  state.counters["runs"] = runs / static_cast<double>(state.iterations());
  state.counters["overhead_ms_per_run"] = 1e3 * overhead / runs;
  state.counters["overhead_share_pct"] = 100.0 * overhead / wall;
}
BENCHMARK(BM_SmokeBatchOverhead)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(2);

}  // namespace
