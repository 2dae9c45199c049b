#pragma once
// Geometric primitives shared by robot links and obstacles.
//
// Every shape is expressed in its own local frame:
//   box      centred at the origin, full edge lengths `size` along x, y, z;
//   sphere   centred at the origin;
//   cylinder centred at the origin, axis along local z, total length `length`;
//   capsule  centred at the origin, axis along local z, segment length `length`
//            (the hemispherical caps add `radius` at each end);
//   convex   a convex polytope, its vertices given in the local frame (issue 12: URDF
//            collision meshes, the convex pieces of a robot's shell).
// Units are metres.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "safeplan/geometry/convex_polytope.hpp"

namespace safeplan {

enum class ShapeType { Box, Sphere, Cylinder, Capsule, Convex };

/// Name used in files and messages ("box", "sphere", "cylinder", "capsule", "convex").
const char* shapeTypeName(ShapeType type);

/// A value type describing one primitive. Construct through the factories, which
/// check the preconditions (strictly positive sizes) and throw std::invalid_argument.
struct Shape {
  ShapeType type = ShapeType::Sphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box only: full edge lengths [m]
  double radius = 0.0;                             ///< sphere, cylinder, capsule [m]
  double length = 0.0;                             ///< cylinder, capsule: along local z [m]
  std::shared_ptr<const ConvexPolytope> polytope;  ///< convex only (shared, immutable)

  static Shape box(const Eigen::Vector3d& size);
  static Shape sphere(double radius);
  static Shape cylinder(double radius, double length);
  static Shape capsule(double radius, double length);
  /// Precondition: polytope is not null.
  static Shape convex(std::shared_ptr<const ConvexPolytope> polytope);

  /// Radius of the smallest origin-centred sphere enclosing the shape.
  double boundingRadius() const;
};

}  // namespace safeplan
