#include "safeplan/batch/batch_runner.hpp"
#include "safeplan/base/json.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <ompl/util/Console.h>

#include "safeplan/base/error.hpp"
#include "safeplan/batch/results_db.hpp"
#include "safeplan/batch/results_log.hpp"
#include "safeplan/batch/run.hpp"
#include "safeplan/batch/workers.hpp"

namespace safeplan::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// One batch process per results folder: a second one would run the same runs.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir) {
    const std::string path = (fs::path(dir) / ".lock").string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0) throw InputError(path, 0, "", "cannot create the results folder's lock file");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(dir, 0, "", "another safeplan batch is writing this results folder");
    }
  }
  ~FolderLock() { ::close(fd_); }

 private:
  int fd_ = -1;
};

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string hms(double seconds) {
  if (!std::isfinite(seconds)) return "--:--";
  const long s = std::lround(seconds);
  std::ostringstream o;
  o << s / 3600 << ":" << std::setw(2) << std::setfill('0') << (s / 60) % 60 << ":" << std::setw(2) << s % 60;
  return o.str();
}

}  // namespace

int defaultWorkers(const BatchSpec& batch) {
  int threads = batch.threads;
  for (const Configuration& c : batch.configurations) threads = std::max(threads, c.threads.value_or(batch.threads));
  // The processors this process may run on (a Slurm task's or a container's share), not
  // the machine's.
  cpu_set_t set;
  CPU_ZERO(&set);
  const int cores = sched_getaffinity(0, sizeof set, &set) == 0 ? std::max(1, CPU_COUNT(&set))
                                                                : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, threads));
}

BatchSummary runBatch(const BatchSpec& batch, const BatchOptions& options, std::ostream& out) {
  const auto t0 = Clock::now();
  if (options.shards < 1 || options.shard < 1 || options.shard > options.shards) {
    throw InputError("command line", 0, "--shard", "expected I/N with 1 <= I <= N");
  }
  std::error_code ec;
  if (fs::exists(fs::symlink_status(options.out_dir, ec)) && !fs::is_directory(options.out_dir, ec)) {
    throw InputError(options.out_dir, 0, "--out", "is not a folder");
  }
  fs::create_directories(options.out_dir, ec);
  if (ec) throw InputError(options.out_dir, 0, "--out", "cannot create the folder: " + ec.message());
  FolderLock lock(options.out_dir);
  const std::string db_path = (fs::path(options.out_dir) / "results.db").string();
  ResultsDb db = ResultsDb::openForBatch(db_path, batch, options.fresh);
  if (options.shards > 1) {
    db.setBatchValue("shard", std::to_string(options.shard) + "/" + std::to_string(options.shards));
  }

  BatchSummary summary;
  const std::set<std::size_t> committed = db.committedRuns();
  std::vector<std::size_t> todo;
  for (std::size_t run = 1; run <= batch.totalRuns(); ++run) {
    if ((run - 1) % options.shards != options.shard - 1) continue;
    ++summary.shard_runs;
    if (committed.count(run)) {
      ++summary.already;
    } else {
      todo.push_back(run);
    }
  }

  // The running medians of each configuration's weighted clearance and awareness, for the
  // progress line (this call's runs and those committed before).
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> costs;
  for (const auto& row : db.query(
           "SELECT r.configuration, runs.weighted_clearance, runs.awareness FROM safeplan_runs r JOIN runs ON "
           "runs.id = r.run WHERE r.status = 'solved'")) {
    if (row[1] && row[2]) {
      costs[*row[0]].first.push_back(std::stod(*row[1]));
      costs[*row[0]].second.push_back(std::stod(*row[2]));
    }
  }

  const int workers = options.workers > 0 ? options.workers : defaultWorkers(batch);
  WorkerOptions wo;
  wo.workers = workers;
  wo.timeout = batch.timeout;
  const std::string results_dir = options.out_dir;
  const auto work = [&batch, &results_dir](std::size_t run) -> std::string {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    json record = executeRun(batch, batch.key(run), results_dir);
    record["worker"] = static_cast<int>(::getpid());
    return jsonText(record);
  };
  const std::size_t total = summary.shard_runs;
  const auto done = [&](const RunReport& report) {
    const RunKey key = batch.key(report.run);
    json record;
    if (report.finished) {
      record = json::parse(report.message);
    } else {
      record = failedRun(key, report.failure);
      record["worker"] = report.worker;
    }
    db.commit(record);
    ++summary.completed;
    const std::string status = record.at("status").get<std::string>();
    if (status == "failed") ++summary.failed;
    const std::string name = batch.plannerName(key.scenario, key.configuration);
    const json& p = record.at("properties");
    if (status == "solved" && p.contains("weighted clearance") && !p.at("weighted clearance").is_null()) {
      costs[batch.configurations[key.configuration].name].first.push_back(p.at("weighted clearance").get<double>());
      costs[batch.configurations[key.configuration].name].second.push_back(p.at("awareness").get<double>());
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const std::size_t done_now = summary.already + summary.completed;
    const double eta = elapsed / static_cast<double>(summary.completed) * static_cast<double>(total - done_now);
    if (options.output == BatchOptions::Output::Lines) {
      out << "run " << report.run << " (" << done_now << "/" << total << ") " << name << " k=" << key.sample << ": "
          << status;
      if (status == "solved") {
        out << ", weighted clearance " << p.at("weighted clearance").get<double>() << " m, awareness "
            << p.at("awareness").get<double>() << " rad";
      }
      if (!record.at("reason").is_null()) out << ": " << record.at("reason").get<std::string>();
      out << " [" << std::fixed << std::setprecision(2) << p.value("wall time", 0.0) << " s]" << std::defaultfloat
          << std::setprecision(6) << "\n"
          << std::flush;
    } else if (options.output == BatchOptions::Output::Progress) {
      std::ostringstream line;
      line << "\r" << done_now << "/" << total << " runs, " << summary.failed << " failed, " << hms(elapsed)
           << " elapsed, ETA " << hms(eta) << " | median clearance/awareness:";
      for (const Configuration& c : batch.configurations) {
        const auto it = costs.find(c.name);
        if (it == costs.end()) continue;
        line << " " << c.name << " " << std::setprecision(3) << median(it->second.first) << "/"
             << median(it->second.second);
      }
      out << line.str() << "\x1b[K" << std::flush;
    }
  };

  const bool finished = runInWorkers(todo, wo, work, done);
  summary.interrupted = !finished;
  summary.elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  if (options.output == BatchOptions::Output::Progress) out << "\n";
  db.addTotalTime(summary.elapsed);
  const auto failed = db.query("SELECT count(*) FROM safeplan_runs WHERE status = 'failed'");
  summary.failed_total = failed.empty() ? 0 : std::stoul(*failed[0][0]);
  if (finished) writeResultsLog(db, (fs::path(options.out_dir) / "results.log").string());
  db.finish();
  return summary;
}

}  // namespace safeplan::batch
