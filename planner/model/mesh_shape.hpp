#pragma once
// URDF collision meshes as shapes (issue 12; internal to the model layer).
#include <string>

#include <Eigen/Core>

#include "safeplan/geometry/shapes.hpp"

namespace safeplan {

/// Where a URDF mesh name points, as an existing file's path:
///  - `package://PKG/REST`: PKG looked for in each folder of $SAFEPLAN_PACKAGE_PATH, then of
///    $ROS_PACKAGE_PATH (colon-separated; a folder named PKG itself, or one holding PKG/), then
///    among the URDF's own ancestor folders (one named PKG, or holding PKG/);
///  - `file:///ABS` and absolute paths as they are;
///  - anything else relative to the folder of `urdf_source` (a file's path).
/// Throws std::invalid_argument saying every place tried.
std::string resolveMeshPath(const std::string& name, const std::string& urdf_source);

/// The convex hull of the STL mesh `name` (resolved as above), its vertices multiplied by
/// `scale` per axis (convex_polytope.hpp says why the hull). Throws InputError (the mesh file
/// cannot be read) or std::invalid_argument (not an STL name, a zero or non-finite scale,
/// vertices that span no volume).
Shape meshShape(const std::string& name, const Eigen::Vector3d& scale, const std::string& urdf_source);

}  // namespace safeplan
