#pragma once
// JSON conventions shared by the project's output files (PLAN.json, SIM.json, the command
// line's reports).
#include <cmath>

#include <nlohmann/json.hpp>

namespace safeplan {

/// A number, or null when it is not finite (no obstacle: an infinite distance): JSON has no
/// infinity.
inline nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace safeplan
