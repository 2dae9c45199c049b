#pragma once
// The batch file (issue 11, batch/README.md): which scenarios, planner configurations,
// budgets, seeds and per-run variations make up a batch. The one reader of the format;
// every problem is an InputError naming the file, the line and the field.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "safeplan/base/error.hpp"
#include "safeplan/ompl/planning.hpp"
#include "safeplan/sim/commanded_trajectory.hpp"

namespace safeplan::batch {

/// One planner configuration: the settings `safeplan plan` takes, by name.
struct Configuration {
  std::string name;
  std::string planner = "birrtstar";
  std::optional<std::array<double, 2>> alpha;  ///< (alpha_1, alpha_2) of Eq. 2; unset: the scenario's
  std::vector<std::string> disable;            ///< BiRRTStar features off ("all" expanded)
  std::optional<double> range;                 ///< [rad]
  std::optional<int> threads;                  ///< overrides the batch's threads
  std::optional<double> target_clearance, target_awareness;
  std::optional<bool> simulate;                ///< overrides the batch's simulate
  /// What follows the planner (issue 14): `shortening: safe | none | ompl-simplify-max`.
  Shortener shortening = Shortener::SafetyPreserving;
  /// How the simulation executes the plan: `trajectory: time-optimal | rest-to-rest`.
  sim::TrajectoryKind trajectory = sim::TrajectoryKind::TimeOptimal;
};

/// A uniform draw over a box [lo, hi] (scalars: size 1), either the value itself or an
/// offset added to the value the scenario file gives.
struct Draw {
  Eigen::VectorXd lo, hi;
  bool offset = false;
};

/// One entry of `vary`: changes to a person or an obstacle, drawn for each run.
struct Variation {
  enum class Target { Human, Obstacle };
  Target target = Target::Human;
  std::string name;                    ///< the person's or obstacle's name in the scenarios
  std::optional<Draw> feet;            ///< human: [x, y] of the feet [m, root frame]
  std::optional<Draw> heading;         ///< human: about +z [rad]
  std::optional<Draw> time;            ///< human with a timeline: shift of its keyframe times [s] (offset only)
  std::optional<Draw> position;        ///< obstacle: [x, y, z] [m, root frame]
  InputLocation location;
};

struct FrameSpec {
  std::vector<std::size_t> samples;  ///< k (1-based) of the runs to render, in every configuration
  double fps = 10.0;
  int width = 320, height = 240;
};

/// Which (sample, scenario, configuration) a run number stands for.
struct RunKey {
  std::size_t run = 0;            ///< 1-based
  std::size_t sample = 0;         ///< k, 1-based
  std::size_t scenario = 0;       ///< index into BatchSpec::scenarios
  std::size_t configuration = 0;  ///< index into BatchSpec::configurations
  std::uint64_t seed = 0;         ///< seed + k - 1
};

struct BatchSpec {
  std::string source;                        ///< the batch file's path
  std::string text;                          ///< its content
  std::string name;
  std::vector<std::string> scenarios;        ///< paths, resolved against the batch file's folder
  std::vector<std::string> scenario_labels;  ///< file stems (unique)
  std::vector<std::string> scenario_texts;   ///< their content (hashed: a changed scenario is another batch)
  std::size_t runs = 1;                      ///< per (scenario, configuration)
  std::uint64_t seed = 1;
  std::optional<double> time;                ///< [s] planning budget; unset: iterations only
  std::uint64_t iterations = 0;              ///< 0: no iteration budget
  int threads = 1;                           ///< per run
  bool simulate = false;
  std::optional<FrameSpec> frames;
  std::optional<std::array<double, 2>> reference;  ///< (weighted clearance [m], awareness [rad]) of the g-score
  double timeout = 0.0;                      ///< [s] a run taking longer fails (default from the budget)
  std::vector<Configuration> configurations;
  std::vector<Variation> vary;

  /// The planner's time limit of every run [s]: the time budget, or with an iteration
  /// budget alone the run's timeout (the iterations end first).
  double planningTime() const { return time.value_or(timeout); }
  std::size_t totalRuns() const { return runs * scenarios.size() * configurations.size(); }
  /// Precondition: 1 <= run <= totalRuns().
  RunKey key(std::size_t run) const;
  /// The planner configuration name as the database and the log show it: the
  /// configuration's name, with "@SCENARIO" when the batch has several scenarios.
  std::string plannerName(std::size_t scenario, std::size_t configuration) const;
  /// Everything that decides the results, defaults applied, as JSON (scenario texts included).
  nlohmann::json resolved() const;
  /// A hash of resolved(): a results folder written for another hash is another batch.
  std::string hash() const;
};

/// The batch resolved() describes (results.db keeps it): the reader of that form, for
/// replaying a run from a results folder alone. `source` names the database in errors.
BatchSpec batchFromResolved(const nlohmann::json& resolved, const std::string& source);

/// Reads and checks a batch file strictly (unknown keys, wrong types, unknown planners or
/// features, scenario files that do not load, variations naming no person or obstacle).
BatchSpec loadBatchFile(const std::string& path);

}  // namespace safeplan::batch
