#include "sphere_tree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "safeplan/collision/simd.hpp"
#include "safeplan/collision/sphere_distance.hpp"
#include "safeplan/geometry/convex_polytope.hpp"

namespace safeplan::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kFanOut = 4;  // one D4 per node

using simd::D4;
namespace sd = sphere_distance;

// Entries e .. e + 3 of a tree moved by p: x' = r x + t, four at a time.
struct Points4 {
  D4 x, y, z;
};
inline Points4 placed(const SphereTree& tree, std::size_t e, const Placement& p) {
  using simd::load, simd::splat;
  const D4 x = load<D4>(tree.x.data() + e), y = load<D4>(tree.y.data() + e), z = load<D4>(tree.z.data() + e);
  return {splat<D4>(p.r[0]) * x + splat<D4>(p.r[1]) * y + splat<D4>(p.r[2]) * z + splat<D4>(p.t[0]),
          splat<D4>(p.r[3]) * x + splat<D4>(p.r[4]) * y + splat<D4>(p.r[5]) * z + splat<D4>(p.t[1]),
          splat<D4>(p.r[6]) * x + splat<D4>(p.r[7]) * y + splat<D4>(p.r[8]) * z + splat<D4>(p.t[2])};
}

inline Eigen::Vector3d placedPoint(const Placement& p, double x, double y, double z) {
  return {p.r[0] * x + p.r[1] * y + p.r[2] * z + p.t[0], p.r[3] * x + p.r[4] * y + p.r[5] * z + p.t[1],
          p.r[6] * x + p.r[7] * y + p.r[8] * z + p.t[2]};
}

inline double smallest(D4 v) { return std::min(std::min(v[0], v[1]), std::min(v[2], v[3])); }

// The 13 directions of a 26-DOP, unit length: the axes, the face diagonals, the body diagonals.
constexpr double kR2 = 0.70710678118654752440, kR3 = 0.57735026918962576451;
constexpr double kDopDirections[13][3] = {{1, 0, 0},     {0, 1, 0},      {0, 0, 1},     {kR2, kR2, 0},   {kR2, -kR2, 0},
                                          {kR2, 0, kR2}, {kR2, 0, -kR2}, {0, kR2, kR2}, {0, kR2, -kR2}, {kR3, kR3, kR3},
                                          {kR3, kR3, -kR3}, {kR3, -kR3, kR3}, {-kR3, kR3, kR3}};

// Distances from four sphere centres (in the shape's frame) minus their radii to a shape: the
// closed forms of sphere_distance.hpp with the depth kept, or a convex piece's face planes
// (ConvexPolytope::planeDistance(), one plane at a time over the four centres).
template <class Shape>
struct ClosedForm {
  D4 a, b, c;
  explicit ClosedForm(const FixedPrimitive& s) : a(simd::splat<D4>(s.a)), b(simd::splat<D4>(s.b)), c(simd::splat<D4>(s.c)) {}
  D4 operator()(const Points4& p, D4 r, double) const { return sd::sphereTo<Shape>(p.x, p.y, p.z, r, a, b, c); }
};
// A convex piece, in three tiers of lower bounds, each asked only where the one before is at
// most `need`: the face planes of its 26-DOP (it encloses the piece), the face plane that
// settled the last evaluation, and every face plane of the piece, one at a time over the four
// centres. Their maximum is again a lower bound.
struct FacePlanes {
  const ConvexPolytope* polytope;
  const FixedPrimitive* shape;
  explicit FacePlanes(const FixedPrimitive& s) : polytope(s.polytope), shape(&s) {}
  D4 dop(const Points4& p) const {
    using simd::splat, simd::vmax;
    D4 best = splat<D4>(-kInf);
    for (int k = 0; k < 13; ++k) {
      const double* n = kDopDirections[k];
      const D4 along = splat<D4>(n[0]) * p.x + splat<D4>(n[1]) * p.y + splat<D4>(n[2]) * p.z;
      best = vmax(best, vmax(along - splat<D4>(shape->dop_hi[k]), splat<D4>(shape->dop_lo[k]) - along));
    }
    return best;
  }
  // The plane that last separated the nearest of four centres: in a descent, siblings and
  // children face the same side of the piece, so that one plane settles most of them without
  // the loop over all (Baxter's torso pieces have up to 167).
  mutable std::size_t hint = 0;
  D4 plane(const Points4& p, std::size_t k) const {
    using simd::splat;
    const Eigen::Vector3d& n = polytope->planeNormals()[k];
    return splat<D4>(n.x()) * p.x + splat<D4>(n.y()) * p.y + splat<D4>(n.z()) * p.z - splat<D4>(polytope->planeOffsets()[k]);
  }
  D4 operator()(const Points4& p, D4 r, double need) const {
    using simd::vmax;
    const D4 box = dop(p) - r;
    if (!(smallest(box) <= need)) return box;
    const D4 hinted = vmax(box, plane(p, hint) - r);
    if (!(smallest(hinted) <= need)) return hinted;
    D4 best = plane(p, 0);
    D4 which = D4{};  // the plane achieving each lane's maximum
    for (std::size_t k = 1; k < polytope->planeNormals().size(); ++k) {
      const D4 d = plane(p, k);
      which = d > best ? simd::splat<D4>(static_cast<double>(k)) : which;
      best = vmax(best, d);
    }
    const D4 out = vmax(box, best - r);
    std::size_t nearest = 0;
    for (std::size_t l = 1; l < 4; ++l) nearest = out[l] < out[nearest] ? l : nearest;
    hint = static_cast<std::size_t>(which[nearest]);
    return out;
  }
};

template <class Distance>
double descendAgainstShape(const SphereTree& a, const Placement& shape_T_a, const Distance& distance, double need,
                           Traversal& ws) {
  using simd::load, simd::splat;
  // The root's own sphere first: a far primitive costs one evaluation.
  const Eigen::Vector3d c = placedPoint(shape_T_a, a.bx[0], a.by[0], a.bz[0]);
  const double whole =
      distance(Points4{splat<D4>(c.x()), splat<D4>(c.y()), splat<D4>(c.z())}, splat<D4>(a.br[0]), need)[0];
  if (whole > need) return whole;
  double best = kInf;
  ws.nodes.clear();
  ws.nodes.push_back(0);
  while (!ws.nodes.empty()) {
    const auto n = static_cast<std::size_t>(ws.nodes.back());
    ws.nodes.pop_back();
    const std::size_t e = kFanOut * n;
    const D4 d = distance(placed(a, e, shape_T_a), load<D4>(a.r.data() + e), need);
    if (a.leaf[n]) {
      const double m = smallest(d);
      best = std::min(best, m);
      if (m <= 0.0) return m;
      continue;
    }
    for (std::size_t k = 0; k < kFanOut; ++k) {
      if (a.child[e + k] < 0) continue;
      // Settled by its sphere: above what is needed, or no nearer than the best so far (then
      // nothing below it can lower the minimum: branch and bound).
      if (d[k] > need || d[k] >= best) {
        best = std::min(best, d[k]);
      } else {
        ws.nodes.push_back(a.child[e + k]);
      }
    }
  }
  return best;
}

}  // namespace

Placement Placement::of(const Eigen::Isometry3d& b_T_a) {
  Placement p{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) p.r[3 * i + j] = b_T_a.linear()(i, j);
    p.t[i] = b_T_a.translation()[i];
  }
  return p;
}

namespace {
// Node `node`'s enclosing sphere: the centre of the box round its spheres' centres, and the
// radius that reaches the far side of each sphere.
void encloseSpheres(SphereTree& tree, std::size_t node, const std::vector<LocalSphere>& s, std::size_t first,
                    std::size_t last) {
  Eigen::Vector3d lo = s[first].center, hi = s[first].center;
  for (std::size_t i = first; i < last; ++i) lo = lo.cwiseMin(s[i].center), hi = hi.cwiseMax(s[i].center);
  const Eigen::Vector3d c = 0.5 * (lo + hi);
  double radius = 0.0;
  for (std::size_t i = first; i < last; ++i) radius = std::max(radius, (s[i].center - c).norm() + s[i].radius);
  tree.bx[node] = c.x(), tree.by[node] = c.y(), tree.bz[node] = c.z(), tree.br[node] = radius;
}

// Splits spheres [first, last) at `at`, both sides spatially apart: the median on the widest
// axis of the centres.
void splitAt(std::vector<LocalSphere>& s, std::size_t first, std::size_t at, std::size_t last) {
  Eigen::Vector3d lo = s[first].center, hi = s[first].center;
  for (std::size_t i = first; i < last; ++i) lo = lo.cwiseMin(s[i].center), hi = hi.cwiseMax(s[i].center);
  Eigen::Index axis = 0;
  (hi - lo).maxCoeff(&axis);
  std::nth_element(s.begin() + static_cast<std::ptrdiff_t>(first), s.begin() + static_cast<std::ptrdiff_t>(at),
                   s.begin() + static_cast<std::ptrdiff_t>(last),
                   [axis](const LocalSphere& u, const LocalSphere& v) { return u.center[axis] < v.center[axis]; });
}

std::int32_t build(SphereTree& tree, std::vector<LocalSphere>& s, std::size_t first, std::size_t last) {
  const std::size_t node = tree.leaf.size();
  tree.bx.push_back(0.0), tree.by.push_back(0.0), tree.bz.push_back(0.0), tree.br.push_back(0.0);
  tree.leaf.push_back(0);
  for (std::size_t k = 0; k < kFanOut; ++k) {
    tree.x.push_back(0.0), tree.y.push_back(0.0), tree.z.push_back(0.0);
    tree.r.push_back(SphereTree::kPadding);
    tree.child.push_back(-1);
  }
  encloseSpheres(tree, node, s, first, last);
  const std::size_t n = last - first;
  const std::size_t e = kFanOut * node;
  if (n <= kFanOut) {
    tree.leaf[node] = 1;
    for (std::size_t k = 0; k < n; ++k) {
      const LocalSphere& sphere = s[first + k];
      tree.x[e + k] = sphere.center.x(), tree.y[e + k] = sphere.center.y(), tree.z[e + k] = sphere.center.z();
      tree.r[e + k] = sphere.radius;
    }
    return static_cast<std::int32_t>(node);
  }
  // A child holds at most `capacity` spheres, the smallest power of four with four children
  // enough: the tree stays balanced and its leaves full. Two rounds of median splits, each
  // at a multiple of the capacity, cut the range into at most four such parts.
  std::size_t capacity = kFanOut;
  while (kFanOut * capacity < n) capacity *= kFanOut;
  std::array<std::size_t, kFanOut + 1> cut{};
  std::size_t parts = 0;
  auto cutInTwo = [&](std::size_t from, std::size_t to) {
    const std::size_t size = to - from;
    if (size <= capacity) {
      cut[parts++] = from;
      return;
    }
    const std::size_t half = (size / 2 + capacity - 1) / capacity * capacity;
    splitAt(s, from, from + half, to);
    cut[parts++] = from;
    cut[parts++] = from + half;
  };
  {
    const std::size_t half = n <= 2 * capacity ? n : (n / 2 + capacity - 1) / capacity * capacity;
    if (half < n) splitAt(s, first, first + half, last);
    cutInTwo(first, first + half);
    if (half < n) cutInTwo(first + half, last);
  }
  cut[parts] = last;
  for (std::size_t k = 0; k < parts; ++k) {
    const std::int32_t child = build(tree, s, cut[k], cut[k + 1]);
    const auto c = static_cast<std::size_t>(child);
    tree.x[e + k] = tree.bx[c], tree.y[e + k] = tree.by[c], tree.z[e + k] = tree.bz[c], tree.r[e + k] = tree.br[c];
    tree.child[e + k] = child;
  }
  return static_cast<std::int32_t>(node);
}
}  // namespace

SphereTree makeSphereTree(std::vector<LocalSphere> spheres) {
  SphereTree tree;
  tree.sphere_count = spheres.size();
  if (!spheres.empty()) build(tree, spheres, 0, spheres.size());
  return tree;
}

FixedPrimitive makeFixedPrimitive(const Shape& shape, const Eigen::Isometry3d& root_T_shape) {
  FixedPrimitive f;
  f.type = shape.type;
  f.shape_T_root = Placement::of(root_T_shape.inverse(Eigen::Isometry));
  switch (shape.type) {
    case ShapeType::Box: f.a = 0.5 * shape.size.x(), f.b = 0.5 * shape.size.y(), f.c = 0.5 * shape.size.z(); break;
    case ShapeType::Sphere: f.a = shape.radius; break;
    case ShapeType::Cylinder:
    case ShapeType::Capsule: f.a = shape.radius, f.b = 0.5 * shape.length; break;
    case ShapeType::Convex: f.polytope = shape.polytope.get(); break;
  }
  // The box round the shape in the root frame: round its vertices (a convex piece), or round
  // the corners of its own box. No allocation (setObstaclePoses() places obstacles with this).
  f.root_lower = Eigen::Vector3d::Constant(kInf), f.root_upper = Eigen::Vector3d::Constant(-kInf);
  auto add = [&](const Eigen::Vector3d& local) {
    const Eigen::Vector3d w = root_T_shape * local;
    f.root_lower = f.root_lower.cwiseMin(w), f.root_upper = f.root_upper.cwiseMax(w);
  };
  if (shape.type == ShapeType::Convex) {
    for (int k = 0; k < 13; ++k) f.dop_lo[k] = kInf, f.dop_hi[k] = -kInf;
    for (const Eigen::Vector3d& v : shape.polytope->vertices()) {
      add(v);
      for (int k = 0; k < 13; ++k) {
        const double along = kDopDirections[k][0] * v.x() + kDopDirections[k][1] * v.y() + kDopDirections[k][2] * v.z();
        f.dop_lo[k] = std::min(f.dop_lo[k], along), f.dop_hi[k] = std::max(f.dop_hi[k], along);
      }
    }
  } else {
    Eigen::Vector3d h(f.a, f.a, f.a);  // sphere
    if (shape.type == ShapeType::Box) h = Eigen::Vector3d(f.a, f.b, f.c);
    if (shape.type == ShapeType::Cylinder) h = Eigen::Vector3d(f.a, f.a, f.b);
    if (shape.type == ShapeType::Capsule) h = Eigen::Vector3d(f.a, f.a, f.b + f.a);
    for (int k = 0; k < 8; ++k) add(Eigen::Vector3d(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(), k & 4 ? h.z() : -h.z()));
  }
  return f;
}

double sphereToBox(const Eigen::Vector3d& centre, double radius, const Eigen::Vector3d& lower,
                   const Eigen::Vector3d& upper) {
  const Eigen::Vector3d outside = (lower - centre).cwiseMax(centre - upper).cwiseMax(0.0);
  return outside.norm() - radius;
}

double treeTreeBound(const SphereTree& a, const Placement& b_T_a, const SphereTree& b, double need, Traversal& ws) {
  using simd::load, simd::splat, simd::vsqrt;
  if (a.empty() || b.empty()) return -kInf;  // no spheres, no bound
  {  // the roots' spheres first: far links cost one distance
    const Eigen::Vector3d c = placedPoint(b_T_a, a.bx[0], a.by[0], a.bz[0]);
    const double whole = (c - Eigen::Vector3d(b.bx[0], b.by[0], b.bz[0])).norm() - a.br[0] - b.br[0];
    if (whole > need) return whole;
  }
  double best = kInf;
  ws.pairs.clear();
  ws.pairs.emplace_back(0, 0);
  while (!ws.pairs.empty()) {
    const auto [ia, ib] = ws.pairs.back();
    ws.pairs.pop_back();
    const auto na = static_cast<std::size_t>(ia), nb = static_cast<std::size_t>(ib);
    const std::size_t ea = kFanOut * na, eb = kFanOut * nb;
    if (a.leaf[na] && b.leaf[nb]) {
      // Four spheres against four: a's placed once, b's one at a time in every lane.
      const Points4 p = placed(a, ea, b_T_a);
      const D4 ra = load<D4>(a.r.data() + ea);
      D4 m = splat<D4>(kInf);
      for (std::size_t k = 0; k < kFanOut; ++k) {
        const D4 dx = p.x - splat<D4>(b.x[eb + k]), dy = p.y - splat<D4>(b.y[eb + k]), dz = p.z - splat<D4>(b.z[eb + k]);
        m = simd::vmin(m, vsqrt(dx * dx + dy * dy + dz * dz) - ra - splat<D4>(b.r[eb + k]));
      }
      const double least = smallest(m);
      best = std::min(best, least);
      if (least <= 0.0) return least;
      continue;
    }
    // Open the larger of the two nodes (a leaf cannot be opened): its four entries against the
    // other node's enclosing sphere.
    const bool open_a = !a.leaf[na] && (b.leaf[nb] || a.br[na] >= b.br[nb]);
    D4 d;
    if (open_a) {
      const Points4 p = placed(a, ea, b_T_a);
      const D4 dx = p.x - splat<D4>(b.bx[nb]), dy = p.y - splat<D4>(b.by[nb]), dz = p.z - splat<D4>(b.bz[nb]);
      d = vsqrt(dx * dx + dy * dy + dz * dz) - load<D4>(a.r.data() + ea) - splat<D4>(b.br[nb]);
    } else {
      const Eigen::Vector3d c = placedPoint(b_T_a, a.bx[na], a.by[na], a.bz[na]);
      const D4 dx = load<D4>(b.x.data() + eb) - splat<D4>(c.x()), dy = load<D4>(b.y.data() + eb) - splat<D4>(c.y()),
               dz = load<D4>(b.z.data() + eb) - splat<D4>(c.z());
      d = vsqrt(dx * dx + dy * dy + dz * dz) - load<D4>(b.r.data() + eb) - splat<D4>(a.br[na]);
    }
    const std::int32_t* child = open_a ? a.child.data() + ea : b.child.data() + eb;
    for (std::size_t k = 0; k < kFanOut; ++k) {
      if (child[k] < 0) continue;
      if (d[k] > need || d[k] >= best) {  // as in descendAgainstShape()
        best = std::min(best, d[k]);
      } else {
        ws.pairs.emplace_back(open_a ? child[k] : ia, open_a ? ib : child[k]);
      }
    }
  }
  return best;
}

double treeShapeBound(const SphereTree& a, const Eigen::Isometry3d& root_T_a, const Eigen::Vector3d& root_centre,
                      const FixedPrimitive& shape, double need, Traversal& ws) {
  if (a.empty()) return -kInf;  // no spheres, no bound
  // The root sphere against the primitive's box in the root frame first, before the
  // placement is composed.
  const double apart = sphereToBox(root_centre, a.br[0], shape.root_lower, shape.root_upper);
  if (apart > need) return apart;
  // shape_T_a = shape_T_root root_T_a, as the loops read it.
  Placement p{};
  const Placement& s = shape.shape_T_root;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      p.r[3 * i + j] = s.r[3 * i] * root_T_a.linear()(0, j) + s.r[3 * i + 1] * root_T_a.linear()(1, j) +
                       s.r[3 * i + 2] * root_T_a.linear()(2, j);
    }
    p.t[i] = s.r[3 * i] * root_T_a.translation().x() + s.r[3 * i + 1] * root_T_a.translation().y() +
             s.r[3 * i + 2] * root_T_a.translation().z() + s.t[i];
  }
  switch (shape.type) {
    case ShapeType::Box: return descendAgainstShape(a, p, ClosedForm<sd::Box<>>(shape), need, ws);
    case ShapeType::Sphere: return descendAgainstShape(a, p, ClosedForm<sd::Sphere<>>(shape), need, ws);
    case ShapeType::Cylinder: return descendAgainstShape(a, p, ClosedForm<sd::Cylinder<>>(shape), need, ws);
    case ShapeType::Capsule: return descendAgainstShape(a, p, ClosedForm<sd::Capsule<>>(shape), need, ws);
    case ShapeType::Convex: break;
  }
  return descendAgainstShape(a, p, FacePlanes(shape), need, ws);
}

}  // namespace safeplan::internal
