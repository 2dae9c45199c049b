#pragma once
// Sphere coverings of primitives (paper §6.1): each robot-link primitive is replaced by a
// set of spheres whose union encloses it, while no point of the union lies farther than a
// tolerance outside the primitive. Distances computed from the spheres are then
// conservative (never larger than the exact distance) and at most `tolerance` smaller.
#include <vector>

#include <Eigen/Core>

#include "safeplan/geometry/shapes.hpp"

namespace safeplan {

/// A sphere in the local frame of the primitive it covers.
struct LocalSphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< [m], primitive frame
  double radius = 0.0;                               ///< [m]
};

/// Covers `shape` (in its local frame) with spheres.
/// Postconditions: (1) every point of the shape lies in at least one sphere;
/// (2) every point of every sphere lies within `tolerance` of the shape.
/// The number of spheres is the smallest within the construction family documented in
/// sphere_cover.cpp. Precondition: tolerance > 0 (std::invalid_argument otherwise).
std::vector<LocalSphere> coverWithSpheres(const Shape& shape, double tolerance);

}  // namespace safeplan
