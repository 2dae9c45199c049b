#include "safeplan/geometry/convex_polytope.hpp"
#include "safeplan/base/error.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Geometry>

extern "C" {
#include <libqhull_r/libqhull_r.h>
}

namespace safeplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string str(const Eigen::Vector3d& v) {
  return "(" + numberText(v.x()) + ", " + numberText(v.y()) + ", " + numberText(v.z()) + ")";
}

// Squared distance from p to triangle (a, b, c): the nearest point is in the face, on an edge
// or a corner, decided by the barycentric regions of p's projection.
double squaredDistanceToTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.squaredNorm();  // corner a
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.squaredNorm();  // corner b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (p - (a + ab * (d1 / (d1 - d3)))).squaredNorm();  // edge ab
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.squaredNorm();  // corner c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (p - (a + ac * (d2 / (d2 - d6)))).squaredNorm();  // edge ac
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).squaredNorm();  // edge bc
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).squaredNorm();  // the face
}

}  // namespace

std::shared_ptr<const ConvexPolytope> ConvexPolytope::hullOf(const std::vector<Eigen::Vector3d>& points) {
  for (const Eigen::Vector3d& c : points) {
    if (!c.allFinite()) throw std::invalid_argument("a mesh vertex is not finite: " + str(c));
  }
  if (points.size() < 4) {
    throw std::invalid_argument("a convex shape needs at least 4 points, got " + std::to_string(points.size()));
  }
  auto poly = std::shared_ptr<ConvexPolytope>(new ConvexPolytope());
  ConvexPolytope& p = *poly;

  // Qhull: "Qt" triangulates the facets; "Qs" searches all points for the initial simplex
  // (robust on thin pieces). Its messages go to a scratch stream, never to the terminal.
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const Eigen::Vector3d& c : points) coords.insert(coords.end(), {c.x(), c.y(), c.z()});
  qhT qh_storage;
  qhT* qh = &qh_storage;
  QHULL_LIB_CHECK
  qh_zero(qh, nullptr);
  char* messages = nullptr;
  std::size_t message_size = 0;
  FILE* err = open_memstream(&messages, &message_size);
  char command[] = "qhull Qt Qs";
  const int status = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, command, nullptr, err);
  std::vector<int> point_vertex(points.size(), -1);
  if (status == 0) {
    facetT* facet;
    FORALLfacets {
      std::array<int, 3> tri{};
      int k = 0;
      vertexT* vertex;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) {
          const int id = qh_pointid(qh, vertex->point);
          if (point_vertex[static_cast<std::size_t>(id)] < 0) {
            point_vertex[static_cast<std::size_t>(id)] = static_cast<int>(p.vertices_.size());
            p.vertices_.push_back(points[static_cast<std::size_t>(id)]);
          }
          tri[k] = point_vertex[static_cast<std::size_t>(id)];
        }
        ++k;
      }
      if (k != 3) continue;  // "Qt" makes every facet a triangle
      p.triangles_.push_back(tri);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(err);
  std::string why = messages ? std::string(messages, message_size) : std::string();
  std::free(messages);
  if (status != 0 || p.triangles_.size() < 4) {
    const std::size_t eol = why.find('\n');
    throw std::invalid_argument("the points span no volume (Qhull: " + (why.empty() ? std::string("no hull") : why.substr(0, eol)) + ")");
  }

  p.lower_ = p.upper_ = p.vertices_.front();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : p.vertices_) {
    p.lower_ = p.lower_.cwiseMin(v);
    p.upper_ = p.upper_.cwiseMax(v);
    centroid += v;
    p.bounding_radius_ = std::max(p.bounding_radius_, v.norm());
  }
  centroid /= static_cast<double>(p.vertices_.size());
  const double diameter = (p.upper_ - p.lower_).norm();
  // Faces outward (away from the centroid, inside a convex solid), one plane per distinct
  // plane (Qt's triangles of one facet share theirs), each moved out to its farthest vertex
  // so that the planes enclose every vertex despite rounding.
  std::vector<std::array<int, 3>> kept;
  for (std::array<int, 3> tri : p.triangles_) {
    const Eigen::Vector3d& a = p.vertices_[static_cast<std::size_t>(tri[0])];
    Eigen::Vector3d n = (p.vertices_[static_cast<std::size_t>(tri[1])] - a).cross(p.vertices_[static_cast<std::size_t>(tri[2])] - a);
    const double twice_area = n.norm();
    if (!(twice_area > 1e-14 * diameter * diameter)) continue;  // a sliver: no plane of its own
    n /= twice_area;
    if (n.dot(a - centroid) < 0.0) {
      std::swap(tri[1], tri[2]);
      n = -n;
    }
    kept.push_back(tri);
    p.triangle_normals_.push_back(n);
    p.triangle_offsets_.push_back(n.dot(a));
    bool known = false;
    for (std::size_t k = 0; k < p.normals_.size() && !known; ++k) known = (p.normals_[k] - n).norm() < 1e-12;
    if (known) continue;
    double h = -kInf;
    for (const Eigen::Vector3d& v : p.vertices_) h = std::max(h, n.dot(v));
    p.normals_.push_back(n);
    p.offsets_.push_back(h);
  }
  p.triangles_ = std::move(kept);
  return poly;
}

double ConvexPolytope::planeDistance(const Eigen::Vector3d& p) const {
  double m = -kInf;
  for (std::size_t k = 0; k < normals_.size(); ++k) m = std::max(m, normals_[k].dot(p) - offsets_[k]);
  return m;
}

double ConvexPolytope::signedDistance(const Eigen::Vector3d& p) const {
  const double plane = planeDistance(p);
  if (plane <= 0.0) return plane;  // inside: minus the distance to the nearest face plane
  // The nearest point q of the surface lies on a face that p is in front of: p - q is in the
  // normal cone at q, a non-negative combination of the normals of the faces through q, so
  // (p - q).(p - q) > 0 makes n.(p - q) > 0 for one of them. Only those triangles are searched
  // (a few of them from any outside point); the margin keeps a face that rounding would put
  // a hair behind p.
  constexpr double kFrontMargin = 1e-9;  // [m]
  double best = kInf;
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    if (triangle_normals_[i].dot(p) - triangle_offsets_[i] < -kFrontMargin) continue;
    const auto& t = triangles_[i];
    best = std::min(best, squaredDistanceToTriangle(p, vertices_[t[0]], vertices_[t[1]], vertices_[t[2]]));
  }
  // The planes were moved out to the farthest vertex; the triangles were not: never report
  // less than the plane bound (the planes enclose the solid).
  return std::max(plane, std::sqrt(best));
}

}  // namespace safeplan
