#pragma once
// Helpers of the batch tests: small batch files, results.db read with SQLite, and the
// processes by parent.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>


namespace safeplan::test {

namespace fs = std::filesystem;

/// A fresh folder under the temporary directory, removed with the object.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) {
    path = fs::temp_directory_path() / ("safeplan-batch-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

inline std::string balloonsPath() { return std::string(SAFEPLAN_SOURCE_DIR) + "/scenarios/balloons.yaml"; }
/// detour.yaml: alice and bob as in balloons.yaml, one balloon (`balloon` on `rod`); BiRRTStar
/// with one thread solves it within 60 iterations, where balloons.yaml's ring of balloons round
/// the shoulder takes about a thousand. For the tests that need solved runs (plans, simulations,
/// frames).
inline std::string detourPath() { return std::string(SAFEPLAN_SOURCE_DIR) + "/scenarios/detour.yaml"; }

/// A batch file on `scenario` (balloons.yaml unless given; its vary has alice, whom both
/// scenarios have): BiRRTStar (two alpha sets) on iteration budgets, one thread, so that
/// every run is reproducible; `extra` is appended (more keys).
inline std::string writeBatch(const TempDir& dir, const std::string& name, int runs, const std::string& extra = "",
                              int iterations = 60, const std::string& scenario = balloonsPath()) {
  const std::string path = dir / (name + ".yaml");
  std::ofstream(path) << "name: " << name << "\n"
                      << "scenarios: [" << scenario << "]\n"
                      << "runs: " << runs << "\n"
                      << "seed: 5\n"
                      << "budget: {iterations: " << iterations << "}\n"
                      << "threads: 1\n"
                      << "configurations:\n"
                      << "  - {name: alpha1, planner: birrtstar, alpha: [0.7, 0.3]}\n"
                      << "  - {name: alpha2, planner: birrtstar, alpha: [0.3, 0.7]}\n"
                      << "vary:\n"
                      << "  - {human: alice, feet: {uniform: [[1.2, -0.7], [1.4, -0.5]]}}\n"
                      << extra;
  return path;
}

/// Rows of a query on a database, every value as text (NULL as nullopt).
using Rows = std::vector<std::vector<std::optional<std::string>>>;
inline Rows query(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  Rows rows;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << "cannot open " << db_path;
    sqlite3_close(db);
    return rows;
  }
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db);
  } else {
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::vector<std::optional<std::string>> row;
      for (int i = 0; i < sqlite3_column_count(s); ++i) {
        if (sqlite3_column_type(s, i) == SQLITE_NULL) {
          row.emplace_back(std::nullopt);
        } else if (sqlite3_column_type(s, i) == SQLITE_FLOAT) {
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.17g", sqlite3_column_double(s, i));
          row.emplace_back(buf);
        } else {
          row.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, i)));
        }
      }
      rows.push_back(std::move(row));
    }
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return rows;
}

/// run -> (status, outcome JSON) of a results folder.
inline std::map<std::string, std::pair<std::string, std::string>> outcomes(const std::string& dir) {
  std::map<std::string, std::pair<std::string, std::string>> out;
  for (const auto& row : query(dir + "/results.db", "SELECT run, status, outcome FROM safeplan_runs ORDER BY run")) {
    out[*row[0]] = {*row[1], *row[2]};
  }
  return out;
}

/// The process ids whose parent is `parent` (from /proc).
inline std::vector<pid_t> childrenOf(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    char state = 0;
    int ppid = 0;
    if (std::sscanf(stat.c_str() + close + 1, " %c %d", &state, &ppid) == 2 && ppid == parent) {
      out.push_back(static_cast<pid_t>(std::stoi(name)));
    }
  }
  return out;
}

}  // namespace safeplan::test
