#pragma once
// The tests' own conversion of the project's shapes to FCL geometry: the independent checks
// must not reuse the engine's (planner/src/fcl_shapes.hpp), which they check.
#include <fcl/fcl.h>

#include <memory>

#include "safeplan/geometry/shapes.hpp"

namespace safeplan::test {

inline std::shared_ptr<fcl::CollisionGeometryd> fclGeometry(const Shape& s) {
  switch (s.type) {
    case ShapeType::Box: return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case ShapeType::Sphere: return std::make_shared<fcl::Sphered>(s.radius);
    case ShapeType::Cylinder: return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case ShapeType::Capsule: return std::make_shared<fcl::Capsuled>(s.radius, s.length);
    case ShapeType::Convex: {
      // A triangle mesh (BVH), not the engine's fcl::Convex: exact distances between
      // surfaces when apart (no penetration depth: a contact is reported as distance 0).
      auto mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      const auto& v = s.polytope->vertices();
      mesh->beginModel();
      for (const auto& t : s.polytope->triangles()) mesh->addTriangle(v[t[0]], v[t[1]], v[t[2]]);
      mesh->endModel();
      return mesh;
    }
  }
  return nullptr;
}

}  // namespace safeplan::test
