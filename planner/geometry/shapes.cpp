#include "safeplan/geometry/shapes.hpp"
#include "safeplan/base/error.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace safeplan {
namespace {

// Sizes must be strictly positive and finite: a zero or NaN size would silently produce an
// empty or undefined shape, and every downstream distance would be meaningless.
void requirePositive(double value, const char* what) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string("safeplan::Shape: ") + what +
                                " must be positive and finite, got " + numberText(value));
  }
}

}  // namespace

const char* shapeTypeName(ShapeType type) {
  switch (type) {
    case ShapeType::Box:
      return "box";
    case ShapeType::Sphere:
      return "sphere";
    case ShapeType::Cylinder:
      return "cylinder";
    case ShapeType::Capsule:
      return "capsule";
    case ShapeType::Convex:
      return "convex";
  }
  return "unknown";
}

Shape Shape::box(const Eigen::Vector3d& size) {
  requirePositive(size.x(), "box size x");
  requirePositive(size.y(), "box size y");
  requirePositive(size.z(), "box size z");
  Shape s;
  s.type = ShapeType::Box;
  s.size = size;
  return s;
}

Shape Shape::sphere(double radius) {
  requirePositive(radius, "sphere radius");
  Shape s;
  s.type = ShapeType::Sphere;
  s.radius = radius;
  return s;
}

namespace {
// Cylinders and capsules share their parameters: a radius and a length along local z.
Shape axialShape(ShapeType type, double radius, double length) {
  const std::string name = shapeTypeName(type);
  requirePositive(radius, (name + " radius").c_str());
  requirePositive(length, (name + " length").c_str());
  Shape s;
  s.type = type;
  s.radius = radius;
  s.length = length;
  return s;
}
}  // namespace

Shape Shape::cylinder(double radius, double length) { return axialShape(ShapeType::Cylinder, radius, length); }

Shape Shape::capsule(double radius, double length) { return axialShape(ShapeType::Capsule, radius, length); }

Shape Shape::convex(std::shared_ptr<const ConvexPolytope> polytope) {
  if (!polytope) throw std::invalid_argument("safeplan::Shape: a convex shape needs its polytope");
  Shape s;
  s.type = ShapeType::Convex;
  s.polytope = std::move(polytope);
  return s;
}

double Shape::boundingRadius() const {
  switch (type) {
    case ShapeType::Box:
      return 0.5 * size.norm();  // farthest point is a corner
    case ShapeType::Sphere:
      return radius;
    case ShapeType::Cylinder:
      return std::hypot(radius, 0.5 * length);  // farthest points are on the cap rims
    case ShapeType::Capsule:
      return 0.5 * length + radius;  // tips of the hemispherical caps
    case ShapeType::Convex:
      return polytope->boundingRadius();  // its farthest vertex
  }
  return 0.0;
}

}  // namespace safeplan
