#pragma once
// Conversion of the project's shapes to FCL geometry (internal header).
#include <fcl/fcl.h>

#include <memory>
#include <vector>

#include "safeplan/geometry/shapes.hpp"

namespace safeplan {

inline std::shared_ptr<fcl::CollisionGeometryd> makeFclGeometry(const Shape& shape) {
  switch (shape.type) {
    case ShapeType::Box: return std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
    case ShapeType::Sphere: return std::make_shared<fcl::Sphered>(shape.radius);
    // FCL's cylinder and capsule are centred with the axis along z, like ours; the capsule
    // length is the segment length without the caps, as ours.
    case ShapeType::Cylinder: return std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
    case ShapeType::Capsule: return std::make_shared<fcl::Capsuled>(shape.radius, shape.length);
    case ShapeType::Convex: {
      // FCL's convex: the vertices and the faces as [count, indices...] runs; GJK works on its
      // vertices (support points), i.e. on the hull the polytope is.
      const ConvexPolytope& p = *shape.polytope;
      auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(p.vertices().begin(), p.vertices().end());
      auto faces = std::make_shared<std::vector<int>>();
      faces->reserve(4 * p.triangles().size());
      for (const auto& t : p.triangles()) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
      return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(p.triangles().size()), faces);
    }
  }
  return nullptr;
}

/// Signed distance of two FCL objects: the FCL distance when apart, minus the
/// penetration depth when they overlap.
inline double fclSignedDistance(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  fcl::DistanceRequestd request;
  // Closed forms for sphere pairs and fast GJK otherwise; but on a convex polytope FCL's own
  // GJK (GST_INDEP) stops early: against an exact triangle-by-triangle reference it was up to
  // 0.96 mm too long for Baxter's torso piece 1 as a link and a box obstacle, where libccd
  // agrees to 2e-16 (DistanceEngine.ExactDistancesToAConvexPolytopeMatchATriangleByTriangle-
  // Reference, 554 separated poses; 1.66 mm with the piece and the box swapped, issue 12). Too
  // long is the unsafe direction, so convex pairs use libccd.
  const bool convex = a.collisionGeometry()->getNodeType() == fcl::GEOM_CONVEX ||
                      b.collisionGeometry()->getNodeType() == fcl::GEOM_CONVEX;
  request.gjk_solver_type = convex ? fcl::GST_LIBCCD : fcl::GST_INDEP;
  request.distance_tolerance = 1e-10;
  fcl::DistanceResultd result;
  fcl::distance(&a, &b, request, result);
  if (result.min_distance > 0.0) return result.min_distance;
  fcl::CollisionRequestd creq(1, true);
  creq.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd cres;
  fcl::collide(&a, &b, creq, cres);
  if (cres.numContacts() == 0) return 0.0;  // touching
  return -cres.getContact(0).penetration_depth;
}

inline bool fclCollide(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  fcl::CollisionRequestd request;
  request.gjk_solver_type = fcl::GST_INDEP;
  fcl::CollisionResultd result;
  fcl::collide(&a, &b, request, result);
  return result.isCollision();
}

}  // namespace safeplan
