#pragma once
// The run and progress properties of a batch (batch/README.md): the one list of what each
// run records, in the order results.db's columns and results.log's lines give them.
// Names are OMPL's benchmark-log property names (words separated by spaces); the database
// column is the name with '_' for ' ', as OMPL's log parser makes it.
#include <string>
#include <vector>

namespace safeplan::batch {

struct Property {
  std::string name;  ///< e.g. "first solution time"
  std::string type;  ///< "REAL", "INTEGER", "BOOLEAN" or "ENUM"
};

/// One row of `runs` per run (the planner's counters included, by their PLAN.json names).
const std::vector<Property>& runProperties();
/// One row of `progress` per timeline sample; the first is "time".
const std::vector<Property>& progressProperties();
/// The property of a planner counter, by its PLAN.json name: '_' become spaces.
std::string counterProperty(const std::string& counter);
/// The database column of a property: spaces become '_'.
std::string columnName(const std::string& property);

/// OMPL's PlannerStatus values as results.db's `status` enum (the `enums` table).
enum class RunStatus : int { InvalidStart = 1, InvalidGoal = 2, Timeout = 4, ExactSolution = 6, Crash = 7 };
/// The descriptions of every PlannerStatus value, 0.., in OMPL's order and words.
const std::vector<std::string>& statusNames();

}  // namespace safeplan::batch
