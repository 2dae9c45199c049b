// safeplan hull MESH... [--scale S] --out OUT.stl: the convex hull of one or more meshes'
// vertices, written as an ASCII STL file (issue 12). This is how the torso and pedestal pieces
// of scenarios/robots/baxter/ were made from Rethink's collision pieces: the distance engine
// uses a mesh's convex hull anyway (convex_polytope.hpp), so writing the hull makes the model
// file say exactly what is checked, with the vertex and face counts it costs.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/base/atomic_file.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/geometry/convex_polytope.hpp"
#include "safeplan/geometry/stl_file.hpp"

namespace safeplan::cli {

Runner addHull(CLI::App& app) {
  struct Options {
    std::vector<std::string> meshes;
    double scale = 1.0;
    std::string name = "hull", out;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("hull", "the convex hull of STL meshes, as an ASCII STL file");
  cmd->add_option("meshes", o->meshes, "STL files (binary or ASCII), in one frame")->required();
  cmd->add_option("--scale", o->scale, "factor applied to every coordinate (default 1: the files are in metres)");
  cmd->add_option("--name", o->name, "the solid's name in the file (default: hull)");
  cmd->add_option("--out", o->out, "the STL file to write (through a temporary file and a rename; '-': standard output)")->required();
  return [cmd, o]() -> int {
    if (!*cmd) return -1;
    checkOutputFile(o->out, "--out", true);  // before any work (issue 13, item 14)
    if (!(o->scale > 0.0)) throw InputError("command line", 0, "--scale", "expected a positive factor");
    std::vector<Eigen::Vector3d> points;
    for (const std::string& mesh : o->meshes) {
      for (const Eigen::Vector3d& p : readStlFile(mesh)) points.push_back(o->scale * p);
    }
    std::shared_ptr<const ConvexPolytope> hull;
    try {
      hull = ConvexPolytope::hullOf(points);
    } catch (const std::invalid_argument& e) {
      throw InputError(o->meshes.front(), 0, "", std::string("has no convex hull: ") + e.what());
    }
    writeTextOutput(o->out, stlText(o->name, hull->vertices(), hull->triangles()), "--out");
    summaryStream(o->out) << "{\"vertices\": " << hull->vertices().size() << ", \"triangles\": " << hull->triangles().size()
              << ", \"lower\": [" << hull->lower().x() << ", " << hull->lower().y() << ", " << hull->lower().z()
              << "], \"upper\": [" << hull->upper().x() << ", " << hull->upper().y() << ", " << hull->upper().z() << "]}\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
