#pragma once
// Shared bits of the command-line tool's subcommands (JSON helpers, exit codes, output).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>

#include <Eigen/Geometry>

#include "safeplan/base/json.hpp"
#include "safeplan/collision/distance_engine.hpp"

namespace safeplan::cli {

using nlohmann::json;

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

inline json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

/// Quaternion [x, y, z, w] with w >= 0 (the sign convention of the Baxter facts sheet).
inline json quat(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return json::array({q.x(), q.y(), q.z(), q.w()});
}

/// The --model option of the commands that measure distances ("spheres" or "exact").
inline void addModelOption(CLI::App* cmd, std::string& model) {
  cmd->add_option("--model", model, "distance model: spheres (default) or exact (FCL)")
      ->check(CLI::IsMember({"spheres", "exact"}));
}
inline DistanceModel modelFrom(const std::string& name) {
  return name == "exact" ? DistanceModel::Exact : DistanceModel::Spheres;
}

}  // namespace safeplan::cli
