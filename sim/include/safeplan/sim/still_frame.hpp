#pragma once
// One frame of the simulated scene at a chosen time (issue 5, `safeplan render`): the plan
// executed up to then, the people on their timelines, the balloons as the arm left them.
#include <optional>
#include <string>

#include "safeplan/ompl/plan_file.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace safeplan::sim {

struct StillOptions {
  double time = 0.0;                 ///< [s] simulated time of the frame, >= 0
  int width = 640, height = 480;     ///< [pixels]
  bool colour_by_clearance = false;  ///< robot coloured by its weighted clearance at the frame
};

/// Simulates `scenario` up to options.time, `plan` executed (nullopt: the robot holds the
/// scenario's start, and no path is drawn), and writes that frame to `out` as a PNG through a
/// temporary file and a rename. Returns the simulated time of the frame [s] (the control step
/// nearest options.time). Throws InputError naming `out` and `out_field` (the option that
/// gave it) when it cannot be written.
double renderStill(const Scenario& scenario, const std::optional<PlanPath>& plan, const StillOptions& options,
                   const std::string& out, const std::string& out_field = "--out");

}  // namespace safeplan::sim
