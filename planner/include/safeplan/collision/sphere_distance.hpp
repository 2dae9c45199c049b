#pragma once
// Signed distances from a sphere to each primitive, for the fast distance model's hot loop.
// All functions are inline, allocation-free and branch-light. The sphere centre is given
// in the primitive's local frame (see shapes.hpp for the frame conventions).
// A negative value is a penetration depth (the signed distance of the centre to the
// primitive's surface minus the sphere radius); it is exact for the centre point.
#include <algorithm>
#include <cmath>

namespace safeplan::sphere_distance {

/// Box with half extents (hx, hy, hz).
inline double toBox(double cx, double cy, double cz, double radius, double hx, double hy,
                    double hz) {
  const double qx = std::abs(cx) - hx;
  const double qy = std::abs(cy) - hy;
  const double qz = std::abs(cz) - hz;
  const double ox = std::max(qx, 0.0);
  const double oy = std::max(qy, 0.0);
  const double oz = std::max(qz, 0.0);
  const double outside = std::sqrt(ox * ox + oy * oy + oz * oz);
  const double inside = std::min(std::max(qx, std::max(qy, qz)), 0.0);
  return outside + inside - radius;
}

/// Sphere of radius `other_radius` centred at the origin.
inline double toSphere(double cx, double cy, double cz, double radius, double other_radius) {
  return std::sqrt(cx * cx + cy * cy + cz * cz) - radius - other_radius;
}

/// Cylinder of radius `cyl_radius`, half length `half_length`, axis z.
inline double toCylinder(double cx, double cy, double cz, double radius, double cyl_radius,
                         double half_length) {
  const double qr = std::sqrt(cx * cx + cy * cy) - cyl_radius;
  const double qz = std::abs(cz) - half_length;
  const double orr = std::max(qr, 0.0);
  const double oz = std::max(qz, 0.0);
  const double outside = std::sqrt(orr * orr + oz * oz);
  const double inside = std::min(std::max(qr, qz), 0.0);
  return outside + inside - radius;
}

/// Capsule of radius `cap_radius` around the segment z in [-half_length, half_length].
inline double toCapsule(double cx, double cy, double cz, double radius, double cap_radius,
                        double half_length) {
  const double z = std::clamp(cz, -half_length, half_length);
  const double dz = cz - z;
  return std::sqrt(cx * cx + cy * cy + dz * dz) - radius - cap_radius;
}

}  // namespace safeplan::sphere_distance
