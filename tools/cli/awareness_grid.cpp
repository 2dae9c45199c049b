// safeplan awareness-grid SCENARIO [--resolution R] --out GRID.csv: the 3-D grid of the
// paper's Fig. 4, the gaze deviation of each person at end-effector positions on a grid.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/base/atomic_file.hpp"
#include "safeplan/base/json.hpp"
#include "safeplan/safety/awareness.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace safeplan::cli {

Runner addAwarenessGrid(CLI::App& app) {
  struct Args {
    std::string scene, out;
    double resolution = 0.05;
    std::vector<double> lo{-0.3, -1.5, -0.6}, hi{1.5, 1.1, 1.2};
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("awareness-grid", "gaze deviation of each person on a 3-D grid (paper Fig. 4), as CSV");
  cmd->add_option("scenario", a->scene, "scenario file (YAML) with people")->required();
  cmd->add_option("--resolution", a->resolution, "grid spacing [m] (default 0.05)");
  cmd->add_option("--min", a->lo, "grid corner x y z [m], root frame (default -0.3 -1.5 -0.6)")->expected(3);
  cmd->add_option("--max", a->hi, "grid corner x y z [m], root frame (default 1.5 1.1 1.2)")->expected(3);
  cmd->add_option("--out", a->out, "CSV file: x,y,z, one column per person, worst ('-': standard output)")->required();
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    checkOutputFile(a->out, "--out", true);  // before any work (issue 13, item 14)
    if (!(a->resolution > 0.0) || !std::isfinite(a->resolution)) {
      throw InputError(a->scene, 0, "--resolution", "expected a positive, finite spacing in metres");
    }
    for (int i = 0; i < 3; ++i) {
      const double lo = a->lo[static_cast<std::size_t>(i)], hi = a->hi[static_cast<std::size_t>(i)];
      if (!std::isfinite(lo)) throw InputError(a->scene, 0, "--min", "expected finite coordinates [m]");
      if (!std::isfinite(hi)) throw InputError(a->scene, 0, "--max", "expected finite coordinates [m]");
      if (!(hi > lo)) throw InputError(a->scene, 0, "--max", "each coordinate must be above the one of --min");
    }
    // The point count in double first: in integers, a tiny spacing overflowed the product and
    // passed the cap (issue 13, item 8).
    constexpr double kMaxPoints = 20'000'000;
    double points = 1.0;
    std::size_t count[3];
    for (int i = 0; i < 3; ++i) {
      const double span = a->hi[static_cast<std::size_t>(i)] - a->lo[static_cast<std::size_t>(i)];
      const double n = std::floor(span / a->resolution + 1e-9) + 1.0;
      points *= n;
      if (!(points <= kMaxPoints)) {
        throw InputError(a->scene, 0, "--resolution", "the grid would have more than 20 million points");
      }
      count[i] = static_cast<std::size_t>(n);
    }
    const World world = loadWorld(a->scene);
    std::ostringstream csv;
    csv << std::setprecision(6) << "x,y,z";
    for (const Viewer& v : world.viewers) csv << "," << v.name;
    csv << ",worst\n";
    for (std::size_t ix = 0; ix < count[0]; ++ix) {
      for (std::size_t iy = 0; iy < count[1]; ++iy) {
        for (std::size_t iz = 0; iz < count[2]; ++iz) {
          const Eigen::Vector3d p(a->lo[0] + a->resolution * static_cast<double>(ix),
                                  a->lo[1] + a->resolution * static_cast<double>(iy),
                                  a->lo[2] + a->resolution * static_cast<double>(iz));
          csv << p.x() << "," << p.y() << "," << p.z();
          for (const Viewer& v : world.viewers) csv << "," << gazeDeviation(v, p, world.awareness.threshold);
          csv << "," << worstGazeDeviation(world.viewers, p, world.awareness.threshold) << "\n";
        }
      }
    }
    writeTextOutput(a->out, csv.str(), "--out");
    summaryStream(a->out) << jsonText(json{{"out", a->out},
                               {"points", count[0] * count[1] * count[2]},
                               {"people", world.viewers.size()},
                               {"threshold", world.awareness.threshold}})
              << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
