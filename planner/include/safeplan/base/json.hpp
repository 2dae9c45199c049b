#pragma once
// JSON conventions shared by the project's output files (PLAN.json, SIM.json, the command
// line's reports).
#include <cmath>

#include <nlohmann/json.hpp>

namespace safeplan {

/// A number, or null when it is not finite (no obstacle: an infinite distance): JSON has no
/// infinity.
inline nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// How every JSON of the project is serialised: `j.dump(indent, ' ', false, kInvalidUtf8)`.
/// A string that is not valid UTF-8 (a file name is bytes, not text; an input file may hold
/// any bytes) is written with U+FFFD in place of each bad byte, not an exception after the
/// work is done (issue 13, item 2).
constexpr auto kInvalidUtf8 = nlohmann::json::error_handler_t::replace;

}  // namespace safeplan
