#pragma once
// The distance from a sphere to each obstacle shape (box, sphere, cylinder, capsule), written
// once for every loop that needs it (paper §6.1): the double-precision sphere loop and its
// recheck of near pairs, the single-precision obstacle lanes (collision/lanes/), and the
// enclosing-sphere bounds of distance_engine.cpp. Each shape is a template over the scalar
// or vector type V of simd.hpp (double, float, D4, F8, F16), so that all of them compute the
// same formula, operation for operation.
//
// The sphere centre is given in the shape's local frame (see geometry/shapes.hpp for the
// frame conventions), with the shape's parameters (a, b, c): box half extents; sphere radius;
// cylinder or capsule radius and half length (c unused). A loop over many spheres of one
// radius minimises key(), which is monotone in the centre's distance to the shape and needs
// no square root for boxes, spheres and capsules; distance(key) turns the minimum into that
// distance, once per run of spheres. A negative distance is a penetration depth; it is exact
// for the centre point.
//
// Like simd.hpp, everything here has internal linkage and calls no library code (the AVX-512
// translation unit includes it).
#include "safeplan/collision/simd.hpp"

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace safeplan::sphere_distance {
namespace {

/// What the formulas give for a centre inside a box or a cylinder.
enum class Inside {
  Depth,  ///< minus the depth below the surface: a signed distance (the double-precision loop)
  Zero,   ///< 0: contact, depth unknown (the single-precision lanes, which leave every pair
          ///< they cannot prove apart to the double-precision loop); saves the inside terms
};

/// sign(key) sqrt(|key|): a signed squared distance back to the distance.
template <class V>
inline V signedRoot(V key) {
  using simd::vabs, simd::vselect, simd::vsqrt;
  const V root = vsqrt(vabs(key));
  return vselect(key >= V{}, root, -root);
}

/// The distance from a box's or a cylinder's key: with Inside::Zero the key is never
/// negative and its root is the distance; with Inside::Depth, signedRoot().
template <Inside I, class V>
inline V keyRoot(V key) {
  if constexpr (I == Inside::Zero) {
    return simd::vsqrt(key);
  } else {
    return signedRoot(key);
  }
}

/// Box with half extents (a, b, c). Key: the squared distance of the centre outside the box,
/// minus the squared depth inside (Inside::Depth) or 0 (Inside::Zero).
template <Inside I = Inside::Depth>
struct Box {
  template <class V>
  static V key(V x, V y, V z, V a, V b, V c) {
    using simd::vabs, simd::vexcess, simd::vmax, simd::vmin, simd::vselect;
    const V ox = vexcess(x, a), oy = vexcess(y, b), oz = vexcess(z, c);
    const V outside = ox * ox + oy * oy + oz * oz;
    if constexpr (I == Inside::Zero) {
      return outside;
    } else {
      const V inside = vmin(vmax(vabs(x) - a, vmax(vabs(y) - b, vabs(z) - c)), V{});  // -depth
      return vselect(outside > V{}, outside, -(inside * inside));
    }
  }
  template <class V>
  static V distance(V key, V, V, V) {
    return keyRoot<I>(key);
  }
};

/// Sphere of radius a centred at the origin. Key: the squared centre distance.
template <Inside = Inside::Depth>
struct Sphere {
  template <class V>
  static V key(V x, V y, V z, V, V, V) {
    return x * x + y * y + z * z;
  }
  template <class V>
  static V distance(V key, V a, V, V) {
    return simd::vsqrt(key) - a;
  }
};

/// Cylinder of radius a and half length b about the z axis. Key: as for the box; the radial
/// distance costs a square root per centre anyway, the squared distance saves the second.
template <Inside I = Inside::Depth>
struct Cylinder {
  template <class V>
  static V key(V x, V y, V z, V a, V b, V) {
    using simd::vabs, simd::vexcess, simd::vmax, simd::vmin, simd::vselect, simd::vsqrt;
    const V radial = vsqrt(x * x + y * y) - a;
    const V orr = vmax(radial, V{}), oz = vexcess(z, b);
    const V outside = orr * orr + oz * oz;
    if constexpr (I == Inside::Zero) {
      return outside;
    } else {
      const V inside = vmin(vmax(radial, vabs(z) - b), V{});  // -depth
      return vselect(outside > V{}, outside, -(inside * inside));
    }
  }
  template <class V>
  static V distance(V key, V, V, V) {
    return keyRoot<I>(key);
  }
};

/// Capsule of radius a about the segment z in [-b, b]. Key: the squared distance to the
/// segment.
template <Inside = Inside::Depth>
struct Capsule {
  template <class V>
  static V key(V x, V y, V z, V, V b, V) {
    using simd::vmax, simd::vmin;
    const V dz = z - vmax(vmin(z, b), -b);
    return x * x + y * y + dz * dz;
  }
  template <class V>
  static V distance(V key, V a, V, V) {
    return simd::vsqrt(key) - a;
  }
};

/// Signed distance of the sphere (centre (x, y, z) in the shape frame, radius r) to the
/// shape with parameters (a, b, c): Shape::distance(Shape::key(...)) - r.
template <class Shape, class V>
inline V sphereTo(V x, V y, V z, V r, V a, V b, V c) {
  return Shape::distance(Shape::key(x, y, z, a, b, c), a, b, c) - r;
}

}  // namespace
}  // namespace safeplan::sphere_distance

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
