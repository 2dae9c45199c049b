#include "safeplan/batch/results_log.hpp"

#include <sstream>

#include <nlohmann/json.hpp>

#include "safeplan/base/atomic_file.hpp"
#include "safeplan/batch/properties.hpp"
#include "safeplan/batch/results_db.hpp"

namespace safeplan::batch {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string cell(const std::optional<std::string>& v) { return v.value_or(""); }

}  // namespace

std::vector<std::string> plannerProperties(const BatchSpec& batch, std::size_t scenario, std::size_t configuration) {
  const Configuration& c = batch.configurations.at(configuration);
  std::string disabled;
  for (const std::string& f : c.disable) disabled += (disabled.empty() ? "" : ",") + f;
  std::vector<std::string> lines = {
      "planner = " + c.planner,
      "scenario = " + batch.scenario_labels.at(scenario),
      "threads = " + std::to_string(c.threads.value_or(batch.threads)),
      "time budget = " + (batch.time ? number(*batch.time) : std::string("none")),
      "iteration budget = " + std::to_string(batch.iterations),
      "disable = " + (disabled.empty() ? std::string("none") : disabled),
  };
  if (c.alpha) lines.push_back("alpha = " + number((*c.alpha)[0]) + "," + number((*c.alpha)[1]));
  if (c.range) lines.push_back("range = " + number(*c.range));
  if (c.target_clearance) lines.push_back("target clearance = " + number(*c.target_clearance));
  if (c.target_awareness) lines.push_back("target awareness = " + number(*c.target_awareness));
  return lines;
}

std::string plannerSettingsText(const BatchSpec& batch, std::size_t scenario, std::size_t configuration) {
  std::string s;
  for (const std::string& line : plannerProperties(batch, scenario, configuration)) s += line + "\n;";
  return s;
}

void writeResultsLog(const ResultsDb& db, const std::string& path) {
  std::ostringstream out;
  const auto exp = db.query(
      "SELECT name, totaltime, timelimit, memorylimit, runcount, version, hostname, cpuinfo, date, seed, setup "
      "FROM experiments WHERE id = 1");
  if (exp.empty()) throw InputError(db.path(), 0, "", "has no experiment");
  const auto& e = exp.front();
  // "safeplan 0.1.0" in the database is "safeplan version 0.1.0" in the log (the parser
  // joins the library name and the version).
  std::string library = cell(e[5]), version = "0.0.0";
  if (const auto space = library.find(' '); space != std::string::npos) {
    version = library.substr(space + 1);
    library = library.substr(0, space);
  }
  out << library << " version " << version << "\n";
  out << "Experiment " << cell(e[0]) << "\n";
  out << "Running on " << cell(e[6]) << "\n";
  out << "Starting at " << cell(e[8]) << "\n";
  // The parser keeps a multi-line value's lines with their newlines: the database holds
  // the text with its last newline.
  out << "<<<|\n" << cell(e[10]) << "|>>>\n";
  out << "<<<|\n" << cell(e[7]) << "|>>>\n";
  out << cell(e[9]) << " is the random seed\n";
  out << cell(e[2]) << " seconds per run\n";
  out << cell(e[3]) << " MB per run\n";
  out << cell(e[4]) << " runs per planner\n";
  out << cell(e[1]) << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (const auto& row : db.query("SELECT description FROM enums WHERE name = 'status' ORDER BY value")) {
    out << "|" << cell(row[0]);
  }
  out << "\n";

  const auto planners = db.query("SELECT id, name, settings FROM plannerConfigs ORDER BY id");
  out << planners.size() << " planners\n";
  std::string run_columns, progress_columns;
  for (const Property& p : runProperties()) run_columns += (run_columns.empty() ? "" : ", ") + columnName(p.name);
  for (const Property& p : progressProperties()) {
    progress_columns += (progress_columns.empty() ? "" : ", ") + columnName(p.name);
  }
  for (const auto& planner : planners) {
    out << cell(planner[1]) << "\n";
    std::vector<std::string> common;
    const std::string settings = cell(planner[2]);
    for (std::size_t start = 0; start < settings.size();) {
      const std::size_t end = settings.find("\n;", start);
      if (end == std::string::npos) break;
      common.push_back(settings.substr(start, end - start));
      start = end + 2;
    }
    out << common.size() << " common properties\n";
    for (const std::string& line : common) out << line << "\n";
    out << runProperties().size() << " properties for each run\n";
    for (const Property& p : runProperties()) out << p.name << " " << p.type << "\n";
    const auto runs = db.query("SELECT id, " + run_columns + " FROM runs WHERE plannerid = " + cell(planner[0]) +
                               " ORDER BY id");
    out << runs.size() << " runs\n";
    for (const auto& run : runs) {
      for (std::size_t i = 1; i < run.size(); ++i) out << cell(run[i]) << "; ";
      out << "\n";
    }
    out << progressProperties().size() << " progress properties for each run\n";
    for (const Property& p : progressProperties()) out << p.name << " " << p.type << "\n";
    out << runs.size() << " runs\n";
    for (const auto& run : runs) {
      for (const auto& sample :
           db.query("SELECT " + progress_columns + " FROM progress WHERE runid = " + cell(run[0]) + " ORDER BY time")) {
        for (const auto& v : sample) out << cell(v) << ",";
        out << ";";
      }
      out << "\n";
    }
    out << ".\n";
  }
  writeFileAtomically(path, out.str(), "results.log");
}

}  // namespace safeplan::batch
