#pragma once
// JSON conventions shared by the project's output files (PLAN.json, SIM.json, the command
// line's reports).
#include <cmath>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace safeplan {

/// A number, or null when it is not finite (no obstacle: an infinite distance): JSON has no
/// infinity.
inline nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
/// The same for a value that may be unset (null too).
inline nlohmann::json finiteOrNull(const std::optional<double>& v) { return v ? finiteOrNull(*v) : nlohmann::json(nullptr); }

/// How every JSON of the project is serialised (indent -1: one line). A string that is not
/// valid UTF-8 (a file name is bytes, not text; an input file may hold any bytes) is written
/// with U+FFFD in place of each bad byte, not an exception after the work is done (issue 13,
/// item 2).
inline std::string jsonText(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace safeplan
