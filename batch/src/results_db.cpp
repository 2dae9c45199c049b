#include "safeplan/batch/results_db.hpp"
#include "safeplan/base/json.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <sqlite3.h>
#include <unistd.h>

#include "safeplan/base/error.hpp"
#include "safeplan/base/interrupt_cleanup.hpp"
#include "safeplan/base/output_target.hpp"
#include "safeplan/batch/machine.hpp"
#include "safeplan/batch/properties.hpp"
#include "safeplan/batch/results_log.hpp"

namespace safeplan::batch {

namespace internal {

// A prepared statement, finalized on destruction.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& source) : db_(db), source_(source) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) fail("cannot prepare '" + sql + "'");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void bind(int i, const nlohmann::json& v) {
    int rc = SQLITE_OK;
    if (v.is_null()) {
      rc = sqlite3_bind_null(stmt_, i);
    } else if (v.is_boolean()) {
      rc = sqlite3_bind_int(stmt_, i, v.get<bool>() ? 1 : 0);
    } else if (v.is_number_integer()) {
      rc = sqlite3_bind_int64(stmt_, i, v.get<sqlite3_int64>());
    } else if (v.is_number_unsigned()) {
      rc = sqlite3_bind_int64(stmt_, i, static_cast<sqlite3_int64>(v.get<std::uint64_t>()));
    } else if (v.is_number_float()) {
      const double d = v.get<double>();
      rc = std::isfinite(d) ? sqlite3_bind_double(stmt_, i, d) : sqlite3_bind_null(stmt_, i);
    } else if (v.is_string()) {
      const std::string& s = v.get_ref<const std::string&>();
      rc = sqlite3_bind_text(stmt_, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
    } else {
      const std::string s = jsonText(v);
      rc = sqlite3_bind_text(stmt_, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
    }
    if (rc != SQLITE_OK) fail("cannot bind a value");
  }
  /// Steps once; true while there is a row.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) fail("statement failed");
    return false;
  }
  void run() {
    step();
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  std::optional<std::string> text(int column) const {
    const int type = sqlite3_column_type(stmt_, column);
    if (type == SQLITE_NULL) return std::nullopt;
    if (type == SQLITE_FLOAT) {
      // Every digit a double needs (SQLite's own text of a real keeps 15).
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", sqlite3_column_double(stmt_, column));
      return std::string(buf);
    }
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
    return std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
  }
  int columns() const { return sqlite3_column_count(stmt_); }
  std::string columnName(int i) const { return sqlite3_column_name(stmt_, i); }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source_, 0, "", what + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  std::string source_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace internal

namespace {

namespace fs = std::filesystem;
using internal::Statement;
using nlohmann::json;

std::string quoted(const std::string& column) { return "\"" + column + "\""; }

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

sqlite3* openFile(const std::string& path, bool create) {
  sqlite3* db = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    const std::string why = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw InputError(path, 0, "", "cannot open the database: " + why);
  }
  sqlite3_busy_timeout(db, 10000);
  return db;
}

bool isResultsDb(sqlite3* db) {
  sqlite3_stmt* s = nullptr;
  bool ok = false;
  if (sqlite3_prepare_v2(db, "SELECT value FROM safeplan_batch WHERE key = 'hash'", -1, &s, nullptr) == SQLITE_OK) {
    ok = sqlite3_step(s) == SQLITE_ROW;
  }
  sqlite3_finalize(s);
  return ok;
}

// The merge's temporary, known to the SIGINT/SIGTERM clean-up while it exists (`batch merge`
// installs it; issue 13, item 15).
class TemporaryInRegistry {
 public:
  explicit TemporaryInRegistry(std::string path) : path_(std::move(path)) { safeplan::internal::registerTemporary(path_, false); }
  ~TemporaryInRegistry() { safeplan::internal::unregisterTemporary(path_); }
  TemporaryInRegistry(const TemporaryInRegistry&) = delete;
  TemporaryInRegistry& operator=(const TemporaryInRegistry&) = delete;

 private:
  std::string path_;
};

void removeDatabase(const std::string& path) {
  // --fresh replaces the database only when it is a regular file (never a link or device).
  for (const std::string& p : {path, path + "-journal", path + "-wal", path + "-shm"}) {
    refuseToReplaceNonRegular(p, "");
    fs::remove(p);
  }
}

}  // namespace

ResultsDb::ResultsDb(std::string path, sqlite3* db) : path_(std::move(path)), db_(db) {
  execute("PRAGMA foreign_keys = ON");
}

ResultsDb::ResultsDb(ResultsDb&& o) noexcept
    : path_(std::move(o.path_)), db_(std::exchange(o.db_, nullptr)), resolved_(std::move(o.resolved_)) {}
ResultsDb& ResultsDb::operator=(ResultsDb&& o) noexcept {
  std::swap(path_, o.path_);
  std::swap(db_, o.db_);
  std::swap(resolved_, o.resolved_);
  return *this;
}

const json& ResultsDb::resolvedBatch() const {
  if (!resolved_) resolved_ = json::parse(batchValue("resolved"));
  return *resolved_;
}
ResultsDb::~ResultsDb() { sqlite3_close(db_); }

ResultsDb ResultsDb::openExisting(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "", "no results database here (expected a file written by safeplan batch)");
  sqlite3* db = openFile(path, false);
  if (!isResultsDb(db)) {
    sqlite3_close(db);
    throw InputError(path, 0, "", "is not a safeplan results database (no safeplan_batch table with a hash)");
  }
  return ResultsDb(path, db);
}

void ResultsDb::startWriting() {
  // While a batch writes: write-ahead logging, synchronous NORMAL. A committed run is in
  // the log once COMMIT returns, so it survives the process being killed at any moment (a
  // transaction cut short is not in the log and the next open ignores it); without an
  // fsync at every commit, a commit costs a fraction of a millisecond instead of several.
  // (A power cut may lose the last commits, never the database's consistency.)
  // finish() turns the log back into a single-file database.
  execute("PRAGMA journal_mode = WAL");
  execute("PRAGMA synchronous = NORMAL");
}

ResultsDb ResultsDb::openForBatch(const std::string& path, const BatchSpec& batch, bool fresh) {
  const fs::path folder = fs::path(path).parent_path();
  std::error_code ec;
  if (!folder.empty()) {
    fs::create_directories(folder, ec);
    if (!fs::is_directory(folder)) throw InputError(folder.string(), 0, "", "cannot create the results folder");
  }
  refuseToReplaceNonRegular(path, "");
  if (fs::exists(fs::symlink_status(path, ec))) {
    sqlite3* db = openFile(path, false);
    if (isResultsDb(db)) {
      ResultsDb r(path, db);
      const std::string hash = r.batchValue("hash");
      if (hash == batch.hash() && !fresh) {
        r.startWriting();
        return r;
      }
      if (!fresh) {
        throw InputError(path, 0, "",
                         "was written for another batch file ('" + r.batchValue("name") + "', hash " + hash +
                             "; this is '" + batch.name + "', hash " + batch.hash() +
                             "): use --fresh to start it over, or another --out");
      }
    } else {
      sqlite3_close(db);
      if (!fresh) throw InputError(path, 0, "", "is not a safeplan results database: use --fresh to replace it");
    }
    removeDatabase(path);
  }
  // Made whole beside its place and renamed into it, so that a batch killed while it
  // creates the database leaves no database behind (only a temporary, removed next time).
  const std::string temporary = (folder / (".results.db.tmp" + std::to_string(::getpid()))).string();
  for (const auto& entry : fs::directory_iterator(folder.empty() ? fs::path(".") : folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(".results.db.tmp", 0) == 0 && entry.is_regular_file(ec) && !entry.is_symlink(ec)) fs::remove(entry.path(), ec);
  }
  {
    ResultsDb t(temporary, openFile(temporary, true));
    t.create(batch);
  }
  fs::rename(temporary, path);
  ResultsDb r(path, openFile(path, false));
  r.startWriting();
  return r;
}

void ResultsDb::execute(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : "unknown error";
    sqlite3_free(err);
    throw InputError(path_, 0, "", "database error: " + why);
  }
}

void ResultsDb::execute(const std::string& sql, const std::string& parameter) {
  Statement s(db_, sql, path_);
  s.bind(1, parameter);
  s.run();
}

void ResultsDb::create(const BatchSpec& batch) {
  execute("BEGIN IMMEDIATE");
  // OMPL's tables exactly as its log parser (ompl_benchmark_statistics.py) creates them,
  // then one column per property, as the parser adds them from a log.
  execute(
      "CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL, "
      "timelimit REAL, memorylimit REAL, runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024), "
      "cpuinfo TEXT, date DATETIME, seed VARCHAR(24), setup TEXT);"
      "CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);"
      "CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));"
      "CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER, "
      "FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE, "
      "FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);"
      "CREATE TABLE progress (runid INTEGER, time REAL, PRIMARY KEY (runid, time), "
      "FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);");
  for (const Property& p : runProperties()) execute("ALTER TABLE runs ADD " + columnName(p.name) + " " + p.type);
  for (const Property& p : progressProperties()) {
    if (p.name != "time") execute("ALTER TABLE progress ADD " + columnName(p.name) + " " + p.type);
  }
  execute(
      "CREATE TABLE safeplan_batch (key TEXT PRIMARY KEY, value TEXT);"
      "CREATE TABLE safeplan_runs (run INTEGER PRIMARY KEY REFERENCES runs(id) ON DELETE CASCADE, scenario INTEGER, "
      "scenario_label TEXT, configuration TEXT, sample INTEGER, seed INTEGER, status TEXT, reason TEXT, "
      "variation TEXT, scenario_yaml TEXT, outcome TEXT, plan TEXT, sim TEXT, frames TEXT, worker INTEGER, "
      "committed TEXT);"
      "CREATE TABLE safeplan_path (run INTEGER REFERENCES runs(id) ON DELETE CASCADE, i INTEGER, q TEXT, "
      "PRIMARY KEY (run, i));"
      "CREATE TABLE safeplan_profile (run INTEGER REFERENCES runs(id) ON DELETE CASCADE, i INTEGER, s REAL, "
      "weighted_clearance REAL, awareness REAL, PRIMARY KEY (run, i));"
      "CREATE TABLE safeplan_contacts (run INTEGER REFERENCES runs(id) ON DELETE CASCADE, i INTEGER, link TEXT, "
      "other TEXT, first_time REAL, last_time REAL, total_impulse REAL, steps INTEGER, PRIMARY KEY (run, i));");

  const Machine m = thisMachine();
  const json resolved = batch.resolved();
  {
    Statement s(db_,
                "INSERT INTO experiments (id, name, totaltime, timelimit, memorylimit, runcount, version, hostname, "
                "cpuinfo, date, seed, setup) VALUES (1, ?, 0, ?, 0, ?, ?, ?, ?, ?, ?, ?)",
                path_);
    s.bind(1, batch.name);
    s.bind(2, batch.time ? json(*batch.time) : json(batch.timeout));
    s.bind(3, batch.runs);
    s.bind(4, "safeplan " + m.version);
    s.bind(5, m.host);
    // As OMPL's parser stores a multi-line value of the log: with its last newline.
    s.bind(6, m.cpu + "\n");
    s.bind(7, utcNow());
    s.bind(8, std::to_string(batch.seed));
    s.bind(9, jsonText(resolved, 1) + "\n");
    s.run();
  }
  {
    Statement s(db_, "INSERT INTO plannerConfigs (id, name, settings) VALUES (?, ?, ?)", path_);
    int id = 1;
    for (std::size_t sc = 0; sc < batch.scenarios.size(); ++sc) {
      for (std::size_t c = 0; c < batch.configurations.size(); ++c) {
        s.bind(1, id++);
        s.bind(2, batch.plannerName(sc, c));
        s.bind(3, plannerSettingsText(batch, sc, c));
        s.run();
      }
    }
  }
  {
    Statement s(db_, "INSERT INTO enums (name, value, description) VALUES ('status', ?, ?)", path_);
    const auto& names = statusNames();
    for (std::size_t i = 0; i < names.size(); ++i) {
      s.bind(1, i);
      s.bind(2, names[i]);
      s.run();
    }
  }
  const std::vector<std::pair<std::string, std::string>> values = {
      {"hash", batch.hash()},          {"name", batch.name},       {"batch_file", batch.text},
      {"batch_path", batch.source},    {"resolved", jsonText(resolved)}, {"revision", m.revision},
      {"safeplan_version", m.version}, {"host", m.host},           {"cpu", m.cpu},
      {"started", utcNow()},           {"total_runs", std::to_string(batch.totalRuns())}};
  for (const auto& [k, v] : values) setBatchValue(k, v);
  execute("COMMIT");
}

std::string ResultsDb::batchValue(const std::string& key) const {
  Statement s(db_, "SELECT value FROM safeplan_batch WHERE key = ?", path_);
  s.bind(1, key);
  return s.step() ? s.text(0).value_or("") : "";
}

void ResultsDb::setBatchValue(const std::string& key, const std::string& value) {
  Statement s(db_, "INSERT OR REPLACE INTO safeplan_batch (key, value) VALUES (?, ?)", path_);
  s.bind(1, key);
  s.bind(2, value);
  s.run();
}

std::set<std::size_t> ResultsDb::committedRuns() const {
  std::set<std::size_t> out;
  Statement s(db_, "SELECT run FROM safeplan_runs", path_);
  while (s.step()) out.insert(static_cast<std::size_t>(std::stoull(*s.text(0))));
  return out;
}

void ResultsDb::commit(const json& r) {
  const std::size_t run = r.at("run").get<std::size_t>();
  const std::size_t scenario = r.at("scenario").get<std::size_t>();
  const std::size_t configuration = r.at("configuration").get<std::size_t>();
  const json& resolved = resolvedBatch();
  const std::size_t configs = resolved.at("configurations").size();
  const std::size_t planner_id = scenario * configs + configuration + 1;

  execute("BEGIN IMMEDIATE");
  try {
    {
      std::string cols = "id, experimentid, plannerid", marks = "?, 1, ?";
      for (const Property& p : runProperties()) {
        cols += ", " + quoted(columnName(p.name));
        marks += ", ?";
      }
      Statement s(db_, "INSERT INTO runs (" + cols + ") VALUES (" + marks + ")", path_);
      s.bind(1, run);
      s.bind(2, planner_id);
      int i = 3;
      const json& props = r.at("properties");
      for (const Property& p : runProperties()) s.bind(i++, props.contains(p.name) ? props.at(p.name) : json(nullptr));
      s.run();
    }
    {
      std::string cols = "runid", marks = "?";
      for (const Property& p : progressProperties()) {
        cols += ", " + quoted(columnName(p.name));
        marks += ", ?";
      }
      // Two samples at the same time (an improvement on a period boundary): the first
      // stays, as OMPL's parser keeps it.
      Statement s(db_, "INSERT OR IGNORE INTO progress (" + cols + ") VALUES (" + marks + ")", path_);
      for (const json& row : r.at("progress")) {
        s.bind(1, run);
        int i = 2;
        for (const Property& p : progressProperties()) s.bind(i++, row.contains(p.name) ? row.at(p.name) : json(nullptr));
        s.run();
      }
    }
    {
      Statement s(db_,
                  "INSERT INTO safeplan_runs (run, scenario, scenario_label, configuration, sample, seed, status, "
                  "reason, variation, scenario_yaml, outcome, plan, sim, frames, worker, committed) "
                  "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                  path_);
      s.bind(1, run);
      s.bind(2, scenario);
      s.bind(3, resolved.at("scenarios").at(scenario).at("label"));
      s.bind(4, resolved.at("configurations").at(configuration).at("name"));
      s.bind(5, r.at("sample"));
      s.bind(6, r.at("seed"));
      s.bind(7, r.at("status"));
      s.bind(8, r.value("reason", json(nullptr)));
      s.bind(9, r.at("variation").is_null() ? json(nullptr) : json(jsonText(r.at("variation"))));
      s.bind(10, r.at("scenario_yaml"));
      s.bind(11, jsonText(r.at("outcome")));
      s.bind(12, r.at("plan").is_null() ? json(nullptr) : json(jsonText(r.at("plan"))));
      s.bind(13, r.at("sim").is_null() ? json(nullptr) : json(jsonText(r.at("sim"))));
      s.bind(14, r.at("frames"));
      s.bind(15, r.value("worker", json(nullptr)));
      s.bind(16, utcNow());
      s.run();
    }
    {
      Statement s(db_, "INSERT INTO safeplan_path (run, i, q) VALUES (?, ?, ?)", path_);
      std::size_t i = 0;
      for (const json& q : r.at("path")) {
        s.bind(1, run);
        s.bind(2, i++);
        s.bind(3, jsonText(q));
        s.run();
      }
    }
    {
      Statement s(db_, "INSERT INTO safeplan_profile (run, i, s, weighted_clearance, awareness) VALUES (?, ?, ?, ?, ?)",
                  path_);
      std::size_t i = 0;
      for (const json& p : r.at("profile")) {
        s.bind(1, run);
        s.bind(2, i++);
        for (int k = 0; k < 3; ++k) s.bind(3 + k, p.at(static_cast<std::size_t>(k)));
        s.run();
      }
    }
    {
      Statement s(db_,
                  "INSERT INTO safeplan_contacts (run, i, link, other, first_time, last_time, total_impulse, steps) "
                  "VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                  path_);
      std::size_t i = 0;
      for (const json& c : r.at("contacts")) {
        s.bind(1, run);
        s.bind(2, i++);
        s.bind(3, c.at("link"));
        s.bind(4, c.at("other"));
        s.bind(5, c.at("first_time"));
        s.bind(6, c.at("last_time"));
        s.bind(7, c.at("total_impulse"));
        s.bind(8, c.at("steps"));
        s.run();
      }
    }
    execute("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void ResultsDb::finish() {
  // One self-contained file again (Planner Arena, copies, read-only opens).
  execute("PRAGMA wal_checkpoint(TRUNCATE)");
  execute("PRAGMA journal_mode = DELETE");
}

void ResultsDb::addTotalTime(double seconds) {
  Statement s(db_, "UPDATE experiments SET totaltime = totaltime + ? WHERE id = 1", path_);
  s.bind(1, seconds);
  s.run();
}

std::map<std::string, std::optional<std::string>> ResultsDb::run(std::size_t number) const {
  Statement s(db_, "SELECT * FROM safeplan_runs WHERE run = ?", path_);
  s.bind(1, number);
  if (!s.step()) throw InputError(path_, 0, "", "has no run " + std::to_string(number));
  std::map<std::string, std::optional<std::string>> out;
  for (int i = 0; i < s.columns(); ++i) out[s.columnName(i)] = s.text(i);
  return out;
}

std::vector<std::vector<std::optional<std::string>>> ResultsDb::query(const std::string& sql) const {
  Statement s(db_, sql, path_);
  std::vector<std::vector<std::optional<std::string>>> rows;
  while (s.step()) {
    std::vector<std::optional<std::string>> row;
    for (int i = 0; i < s.columns(); ++i) row.push_back(s.text(i));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::size_t mergeResults(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError("command line", 0, "DIR", "expected at least one results folder to merge");
  std::vector<std::string> paths;
  std::string hash;
  std::set<std::size_t> seen;
  for (const std::string& d : dirs) {
    const std::string p = (fs::path(d) / "results.db").string();
    ResultsDb db = ResultsDb::openExisting(p);
    const std::string h = db.batchValue("hash");
    if (hash.empty()) hash = h;
    if (h != hash) {
      throw InputError(p, 0, "", "comes from another batch file (hash " + h + ", the first folder's is " + hash + ")");
    }
    for (std::size_t run : db.committedRuns()) {
      if (!seen.insert(run).second) throw InputError(p, 0, "", "holds run " + std::to_string(run) + " that another folder holds too");
    }
    paths.push_back(p);
  }
  fs::create_directories(out_dir);
  const std::string target = (fs::path(out_dir) / "results.db").string();
  std::error_code ec;
  for (const std::string& p : paths) {
    if (fs::equivalent(p, target, ec)) throw InputError(target, 0, "", "is one of the folders merged; choose another --out");
  }
  const std::string temporary = (fs::path(out_dir) / (".results.db.tmp" + std::to_string(::getpid()))).string();
  fs::remove(temporary, ec);
  const TemporaryInRegistry registered(temporary);
  {
    // The first shard as the base (its experiment, configurations and enums are every
    // shard's: they come from the same batch file), then the other shards' runs.
    ResultsDb first = ResultsDb::openExisting(paths.front());
    first.execute("VACUUM INTO ?", temporary);
  }
  try {
    ResultsDb merged = ResultsDb::openExisting(temporary);
    // No journal file: a failed merge removes the temporary whole, and a journal beside it
    // would be a second file for SIGINT's clean-up to miss.
    merged.execute("PRAGMA journal_mode = MEMORY");
    double total = 0.0;
    for (std::size_t i = 1; i < paths.size(); ++i) {
      merged.execute("ATTACH DATABASE ? AS shard", paths[i]);
      merged.execute("BEGIN IMMEDIATE");
      for (const char* table :
           {"runs", "progress", "safeplan_runs", "safeplan_path", "safeplan_profile", "safeplan_contacts"}) {
        merged.execute(std::string("INSERT INTO main.") + table + " SELECT * FROM shard." + table);
      }
      const auto t = merged.query("SELECT totaltime FROM shard.experiments WHERE id = 1");
      if (!t.empty() && t[0][0]) total += std::stod(*t[0][0]);
      merged.execute("COMMIT");
      merged.execute("DETACH DATABASE shard");
    }
    merged.addTotalTime(total);
    merged.setBatchValue("merged_from", std::to_string(paths.size()) + " folders");
    merged.finish();
    writeResultsLog(merged, (fs::path(out_dir) / "results.log").string());
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
  try {
    refuseToReplaceNonRegular(target, "");
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
  fs::rename(temporary, target);
  // The rendered frames go with their runs (safeplan_runs.frames is relative to the folder).
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    if (fs::equivalent(dirs[i], out_dir, ec)) continue;
    const ResultsDb db = ResultsDb::openExisting(paths[i]);
    for (const auto& row : db.query("SELECT frames FROM safeplan_runs WHERE frames IS NOT NULL")) {
      const fs::path from = fs::path(dirs[i]) / *row[0], to = fs::path(out_dir) / *row[0];
      if (!fs::is_directory(from)) continue;
      fs::create_directories(to);
      fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    }
  }
  return seen.size();
}

}  // namespace safeplan::batch
