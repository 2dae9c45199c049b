#pragma once
// A convex polytope in its own local frame (issue 12): the collision shape of a URDF mesh,
// e.g. one of the pieces Baxter's torso and pedestal are decomposed into. It is the convex
// hull of the mesh's vertices (Qhull, from Debian): never smaller than the mesh, so every
// distance to it is at most the distance to the mesh (conservative), and equal to it for a
// convex piece. The pieces of Baxter's shell as published are not convex (faces of torso
// piece 1 up to 7 cm inside its hull, of pedestal piece 2 13 cm: ConvexPolytope.Baxters-
// ShellPiecesLoadAsHulls prints them) and some are not closed, so the hull is what can be
// trusted, at the price of being larger than the piece where it is not convex. Made only by
// hullOf(); immutable and shared by every Shape that uses it.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace safeplan {

class ConvexPolytope {
 public:
  /// The convex hull of `points` [m], local frame (for a mesh, its triangles' corners).
  /// Throws std::invalid_argument when a coordinate is not finite or the points span no
  /// volume (fewer than 4, or all in one plane).
  static std::shared_ptr<const ConvexPolytope> hullOf(const std::vector<Eigen::Vector3d>& points);

  /// Distinct vertices [m], local frame.
  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }
  /// Triangles as vertex indices, counter-clockwise seen from outside.
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }
  /// The face planes, one per distinct plane: unit outward normal n and offset h, the
  /// polytope being { x : n . x <= h for every plane }.
  const std::vector<Eigen::Vector3d>& planeNormals() const { return normals_; }
  const std::vector<double>& planeOffsets() const { return offsets_; }

  /// Radius of the smallest sphere about the local origin that encloses the polytope.
  double boundingRadius() const { return bounding_radius_; }
  /// Axis-aligned bounds of the vertices, local frame.
  const Eigen::Vector3d& lower() const { return lower_; }
  const Eigen::Vector3d& upper() const { return upper_; }

  /// max over planes of (n . p - h): minus the depth of p when p is inside (exact: the
  /// distance to the boundary of a convex set is that to its nearest face plane), and a lower
  /// bound of p's distance when outside (exact in front of a face, smaller near edges and
  /// corners).
  double planeDistance(const Eigen::Vector3d& p) const;
  /// Signed distance of p to the polytope: exact outside (to the nearest point of the
  /// surface) and inside (minus the depth).
  double signedDistance(const Eigen::Vector3d& p) const;

 private:
  ConvexPolytope() = default;
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<std::array<int, 3>> triangles_;
  std::vector<Eigen::Vector3d> triangle_normals_;  // per triangle: its outward unit normal n
  std::vector<double> triangle_offsets_;           // and n . (its first corner)
  std::vector<Eigen::Vector3d> normals_;
  std::vector<double> offsets_;
  double bounding_radius_ = 0.0;
  Eigen::Vector3d lower_ = Eigen::Vector3d::Zero(), upper_ = Eigen::Vector3d::Zero();
};

}  // namespace safeplan
