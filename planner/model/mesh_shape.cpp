#include "mesh_shape.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "safeplan/geometry/convex_polytope.hpp"
#include "safeplan/geometry/stl_file.hpp"

namespace safeplan {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> searchPath(const char* variable) {
  std::vector<fs::path> out;
  const char* value = std::getenv(variable);
  if (!value) return out;
  std::string rest = value;
  while (!rest.empty()) {
    const std::size_t colon = rest.find(':');
    const std::string entry = rest.substr(0, colon);
    if (!entry.empty()) out.emplace_back(entry);
    rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
  }
  return out;
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

std::string resolveMeshPath(const std::string& name, const std::string& urdf_source) {
  const std::string package_scheme = "package://", file_scheme = "file://";
  const fs::path urdf_dir = fs::absolute(fs::path(urdf_source)).parent_path();
  if (name.rfind(package_scheme, 0) == 0) {
    const std::string rest = name.substr(package_scheme.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos || slash == 0 || slash + 1 == rest.size()) {
      throw std::invalid_argument("expected package://PACKAGE/PATH");
    }
    const std::string package = rest.substr(0, slash);
    const fs::path inside = rest.substr(slash + 1);
    std::vector<fs::path> tried;
    auto tryRoot = [&](const fs::path& folder) {
      // The folder is the package itself, or holds it.
      for (const fs::path& candidate : {folder.filename() == package ? folder / inside : fs::path(),
                                        folder / package / inside}) {
        if (candidate.empty()) continue;
        tried.push_back(candidate);
        if (isFile(candidate)) return true;
      }
      return false;
    };
    for (const char* variable : {"SAFEPLAN_PACKAGE_PATH", "ROS_PACKAGE_PATH"}) {
      for (const fs::path& folder : searchPath(variable)) {
        if (tryRoot(folder)) return tried.back().lexically_normal().string();
      }
    }
    for (fs::path folder = urdf_dir; !folder.empty(); folder = folder.parent_path()) {
      if (tryRoot(folder)) return tried.back().lexically_normal().string();
      if (folder == folder.root_path()) break;
    }
    std::string list;
    for (const fs::path& t : tried) list += (list.empty() ? "" : ", ") + t.string();
    throw std::invalid_argument("package '" + package + "' not found (tried " + list +
                                "); set SAFEPLAN_PACKAGE_PATH to the folder that holds it");
  }
  fs::path path = name.rfind(file_scheme, 0) == 0 ? fs::path(name.substr(file_scheme.size())) : fs::path(name);
  if (path.is_relative()) path = urdf_dir / path;
  path = path.lexically_normal();
  if (!isFile(path)) throw std::invalid_argument("no such file: " + path.string());
  return path.string();
}

Shape meshShape(const std::string& name, const Eigen::Vector3d& scale, const std::string& urdf_source) {
  std::string extension = fs::path(name).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".stl") {
    throw std::invalid_argument("only STL collision meshes are read (convex pieces, binary or ASCII)");
  }
  if (!scale.allFinite() || (scale.array() == 0.0).any()) {
    throw std::invalid_argument("the scale must be three finite, non-zero factors");
  }
  const std::string path = resolveMeshPath(name, urdf_source);
  std::vector<Eigen::Vector3d> corners = readStlFile(path);
  for (Eigen::Vector3d& c : corners) c = c.cwiseProduct(scale);
  try {
    return Shape::convex(ConvexPolytope::hullOf(corners));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace safeplan
