#pragma once
// Shared bits of the command-line tool's subcommands (JSON helpers, exit codes, output).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "safeplan/cost.hpp"
#include "safeplan/distance_engine.hpp"
#include "safeplan/path_cost.hpp"

namespace safeplan::cli {

using nlohmann::json;

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;

inline json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

/// Quaternion [x, y, z, w] with w >= 0 (the sign convention of the Baxter facts sheet).
inline json quat(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return json::array({q.x(), q.y(), q.z(), q.w()});
}

/// Infinite distances (no obstacle) are written as null: JSON has no infinity.
inline json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// The --model option of the commands that measure distances ("spheres" or "exact").
inline void addModelOption(CLI::App* cmd, std::string& model) {
  cmd->add_option("--model", model, "distance model: spheres (default) or exact (FCL)")
      ->check(CLI::IsMember({"spheres", "exact"}));
}
inline DistanceModel modelFrom(const std::string& name) {
  return name == "exact" ? DistanceModel::Exact : DistanceModel::Spheres;
}

/// A state's or segment's cost (Eq. 3, 4), both layers: weighted clearance wf * delta [m]
/// and awareness deviation [rad].
json costJson(const Cost& c);

/// A valid path's cost (Eq. 7), both layers, and the pair that sets its weighted clearance:
/// "clearance" is that pair's distance delta [m], "weighted_clearance" = weight * clearance.
/// null for a path without segments.
json pathCostJson(const PathCost& c, const DistanceEngine& engine);

/// Writes `text` to `path` through a temporary file in the same folder and a rename, so
/// that the file is either complete or absent. Throws InputError when it cannot.
void writeWhole(const std::string& path, const std::string& text, const std::string& field);

}  // namespace safeplan::cli
