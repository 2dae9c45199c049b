#pragma once
// results.db (issue 11, batch/README.md): the one writer and reader of a batch's SQLite
// database, in the schema of OMPL's benchmark database plus safeplan's own tables.
// Each run is committed in one transaction with all its rows, so a batch killed at any
// moment leaves only whole runs behind.
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "safeplan/batch/batch_file.hpp"

struct sqlite3;

namespace safeplan::batch {

namespace internal {
class Statement;
}

class ResultsDb {
 public:
  /// Opens `path` for `batch`, creating it (and its folder) when absent. Throws InputError
  /// naming the file when it is not a regular file, not a safeplan results database, or was
  /// written for another batch (another hash) — unless `fresh`, which starts it over.
  static ResultsDb openForBatch(const std::string& path, const BatchSpec& batch, bool fresh);
  /// Opens an existing results database (read and write). Throws InputError naming it when
  /// it is missing or not a safeplan results database.
  static ResultsDb openExisting(const std::string& path);

  ResultsDb(ResultsDb&&) noexcept;
  ResultsDb& operator=(ResultsDb&&) noexcept;
  ~ResultsDb();

  const std::string& path() const { return path_; }
  /// A value of the safeplan_batch table ("" when absent).
  std::string batchValue(const std::string& key) const;
  void setBatchValue(const std::string& key, const std::string& value);
  /// The run numbers committed so far.
  std::set<std::size_t> committedRuns() const;
  /// Commits a run record (run.hpp) in one transaction: its runs row, progress rows and
  /// the rows of safeplan's tables.
  void commit(const nlohmann::json& record);
  /// Ends writing: the write-ahead log folded into the database file, which is then a
  /// single self-contained file (no -wal, -shm).
  void finish();
  /// Adds to experiments.totaltime [s].
  void addTotalTime(double seconds);

  /// One run as committed: safeplan_runs' columns by name (run, scenario, scenario_label,
  /// configuration, sample, seed, status, reason, variation, scenario_yaml, outcome, plan,
  /// sim, frames). Throws InputError naming the database when there is no such run.
  std::map<std::string, std::optional<std::string>> run(std::size_t number) const;
  /// SELECT rows as text (NULL as nullopt): for the log writer and merging.
  std::vector<std::vector<std::optional<std::string>>> query(const std::string& sql) const;
  /// Runs SQL that returns nothing (ATTACH, INSERT ... SELECT, PRAGMA ...).
  void execute(const std::string& sql);
  /// The same with one text bound to its `?` (a file name: never spliced into the SQL).
  void execute(const std::string& sql, const std::string& parameter);

 private:
  ResultsDb(std::string path, sqlite3* db);
  void create(const BatchSpec& batch);
  void startWriting();
  /// safeplan_batch.resolved, parsed once (commit() needs it for every run).
  const nlohmann::json& resolvedBatch() const;
  std::string path_;
  sqlite3* db_ = nullptr;
  mutable std::optional<nlohmann::json> resolved_;
};

/// Merges the results folders of shards of one batch into `out_dir` (results.db and
/// results.log). Throws InputError when a folder is not a results folder, the folders come
/// from different batch files, or two hold the same run. Returns the number of runs merged.
std::size_t mergeResults(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace safeplan::batch
