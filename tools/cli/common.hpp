#pragma once
// Shared bits of the command-line tool's subcommands (JSON helpers, exit codes, output).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "safeplan/base/json.hpp"
#include "safeplan/base/output_target.hpp"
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

/// A check for a number option: finite and within [lo, hi]. CLI11's NonNegativeNumber and
/// Range let NaN through (every comparison with it is false), and an unsigned option takes
/// "-1" as 2^64 - 1 (issue 13, items 12 and 20).
inline CLI::Validator finiteWithin(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0.0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != text.size() || !std::isfinite(v) || v < lo || v > hi) {
          std::ostringstream range;
          range << "expected a finite number from " << lo << " to " << hi << ", got '" << text << "'";
          return range.str();
        }
        return {};
      },
      "", "finiteWithin");
}

/// Where a command prints its summary: standard output, or standard error when its output
/// itself goes to standard output (--out -), which then holds only that output.
inline std::ostream& summaryStream(const std::string& out) { return isStandardOutput(out) ? std::cerr : std::cout; }

/// The --model option of the commands that measure distances ("spheres" or "exact").
inline void addModelOption(CLI::App* cmd, std::string& model) {
  cmd->add_option("--model", model, "distance model: spheres (default) or exact (FCL)")
      ->check(CLI::IsMember({"spheres", "exact"}));
}
inline DistanceModel modelFrom(const std::string& name) {
  return name == "exact" ? DistanceModel::Exact : DistanceModel::Spheres;
}

}  // namespace safeplan::cli
