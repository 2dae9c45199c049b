#pragma once
// Self-collision by the sphere model (issue 15; internal header of the collision layer).
//
// A link's spheres (its cover, sphere_cover.hpp: they enclose the link's primitives) as a tree
// of fan-out four: a leaf node holds four spheres, an inner node four child nodes, and every
// node stores, beside its own enclosing sphere, its four entries side by side (structure of
// arrays), so that one 4-double vector (simd::D4) measures all four at once. Two bounds come
// out of it, both lower bounds on the distance between the real geometries, because the
// spheres enclose them and a node's sphere encloses its spheres:
//  - treeTreeBound():  two links' trees (both links moving);
//  - treeShapeBound(): one link's tree against one primitive of a link that does not move
//                      with the group (torso, pedestal, head, the other arm at its reference),
//                      its exact closed form or convex face planes, so that only one side is
//                      covered.
// Both descend only where an entry's bound is at most `need`: far parts are settled by their
// enclosing spheres, as the VAMP planner's per-link bounding spheres settle far links. A
// bound <= 0 is not a contact (the spheres over-cover by up to their tolerance): the engine
// then asks FCL, so that every contact verdict stays exact.
//
// Hot loop rules (as the obstacle loops): no allocation once a Traversal has been used, no
// virtual call, one formula per shape pair (sphere_distance.hpp).
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/collision/sphere_cover.hpp"
#include "safeplan/geometry/shapes.hpp"

namespace safeplan::internal {

/// A rigid transform as the loops read it: x' = r x + t, r row-major.
struct Placement {
  double r[9];
  double t[3];
  static Placement of(const Eigen::Isometry3d& b_T_a);
};

/// Plain data, read by the traversals below; made only by makeSphereTree().
struct SphereTree {
  // Node n (the root is node 0): its own enclosing sphere (bx, by, bz, br)[n]; its entries
  // e = 4n .. 4n + 3: (x, y, z, r)[e] are the enclosing spheres of its child nodes (child[e],
  // an inner node) or its spheres (a leaf node). Unused entries have radius kPadding and
  // child -1, so that every distance to them is huge and none is descended.
  static constexpr double kPadding = -1e30;
  std::vector<double> bx, by, bz, br;
  std::vector<double> x, y, z, r;
  std::vector<std::int32_t> child;
  std::vector<std::uint8_t> leaf;
  std::size_t sphere_count = 0;

  bool empty() const { return leaf.empty(); }
  /// The sphere enclosing every sphere of the tree (link frame); radius -1 when empty.
  Eigen::Vector3d centre() const { return empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(bx[0], by[0], bz[0]); }
  double radius() const { return empty() ? -1.0 : br[0]; }
};

/// The tree of `spheres` (link frame): recursive splits at the median of the centres' widest
/// axis, two levels per node, so that siblings are compact. An empty list gives an empty tree.
SphereTree makeSphereTree(std::vector<LocalSphere> spheres);

/// One primitive of a link that does not move, as treeShapeBound() reads it: the rotation
/// and translation taking root-frame points into the primitive's frame, and its parameters
/// (box half extents; sphere radius; cylinder or capsule radius and half length), or its
/// polytope (owned by the link's shape, which outlives this).
struct FixedPrimitive {
  ShapeType type = ShapeType::Sphere;
  Placement shape_T_root{};
  double a = 0.0, b = 0.0, c = 0.0;
  const ConvexPolytope* polytope = nullptr;
  /// A convex piece's 26-DOP, its frame: the slab lo[k] <= n_k . x <= hi[k] round its
  /// vertices for the 13 directions n_k of kDopDirections (axes, face and body diagonals),
  /// a polytope of 26 faces that encloses the piece, so that its face-plane distance is a
  /// lower bound at a sixth of the planes of Baxter's largest torso piece (167).
  double dop_lo[13] = {}, dop_hi[13] = {};
  /// The box round it in the root frame (axis-aligned), whose distance is a lower bound on its own.
  Eigen::Vector3d root_lower = Eigen::Vector3d::Zero(), root_upper = Eigen::Vector3d::Zero();
};

/// The distance from the sphere (centre, radius) to the axis-aligned box [lower, upper] when
/// the centre is outside it, else minus the radius: a lower bound on the sphere's distance to
/// anything inside the box.
double sphereToBox(const Eigen::Vector3d& centre, double radius, const Eigen::Vector3d& lower,
                   const Eigen::Vector3d& upper);
FixedPrimitive makeFixedPrimitive(const Shape& shape, const Eigen::Isometry3d& root_T_shape);

/// Scratch space of the traversals (one per thread).
struct Traversal {
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  std::vector<std::int32_t> nodes;
};

/// A lower bound on the distance between the geometries tree `a` and tree `b` enclose, with
/// b_T_a placing a's link frame in b's. Equal to the smallest sphere-sphere distance wherever
/// that is at most `need`; elsewhere it is an enclosing sphere's distance, above `need`. Stops
/// at the first two spheres that touch (distance <= 0) and returns that distance. -inf (no
/// bound) when either tree is empty.
double treeTreeBound(const SphereTree& a, const Placement& b_T_a, const SphereTree& b, double need, Traversal& ws);

/// The same between tree `a` (root_T_a placing its link frame in the root frame) and a fixed
/// primitive: the spheres' signed distances to the exact shape (face planes for a convex
/// piece: a lower bound, exact in front of a face). -inf when the tree is empty.
/// `root_centre` is a's root sphere centre in the root frame (root_T_a a.centre()).
double treeShapeBound(const SphereTree& a, const Eigen::Isometry3d& root_T_a, const Eigen::Vector3d& root_centre,
                      const FixedPrimitive& shape, double need, Traversal& ws);

}  // namespace safeplan::internal
