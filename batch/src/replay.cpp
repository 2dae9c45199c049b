#include "safeplan/batch/replay.hpp"

#include <filesystem>

#include <nlohmann/json.hpp>
#include <ompl/util/Console.h>

#include "safeplan/base/atomic_file.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/base/output_target.hpp"
#include "safeplan/batch/batch_file.hpp"
#include "safeplan/batch/results_db.hpp"
#include "safeplan/batch/run.hpp"

namespace safeplan::batch {

ReplayResult replayRun(const std::string& dir, std::size_t run, const std::string& out_dir, bool frames) {
  namespace fs = std::filesystem;
  const std::string db_path = (fs::path(dir) / "results.db").string();
  const ResultsDb db = ResultsDb::openExisting(db_path);
  const BatchSpec batch = batchFromResolved(nlohmann::json::parse(db.batchValue("resolved")), db_path);
  if (run < 1 || run > batch.totalRuns()) {
    throw InputError("command line", 0, "RUN", "expected a run from 1 to " + std::to_string(batch.totalRuns()));
  }
  const auto row = db.run(run);
  const std::optional<std::string>& yaml = row.at("scenario_yaml");
  if (!yaml) throw InputError(db_path, 0, "", "run " + std::to_string(run) + " failed before its scenario was made");
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir)) throw InputError(out_dir, 0, "--out", "cannot create the folder");
  // Every output checked before the run is planned and simulated (issue 13, item 14).
  for (const char* name : {"scenario.yaml", "PLAN.json", "SIM.json"}) {
    checkOutputFile((fs::path(out_dir) / name).string(), "--out", false);
  }
  writeFileAtomically((fs::path(out_dir) / "scenario.yaml").string(), *yaml, "--out");

  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const ReplayFiles files{out_dir, frames};
  const nlohmann::json variation = row.at("variation") ? nlohmann::json::parse(*row.at("variation")) : nlohmann::json();
  const nlohmann::json record = runScenario(batch, batch.key(run), *yaml, variation, dir, &files);
  ReplayResult r;
  r.status = record.at("status").get<std::string>();
  r.same_outcome = row.at("outcome") && nlohmann::json::parse(*row.at("outcome")) == record.at("outcome");
  return r;
}

}  // namespace safeplan::batch
