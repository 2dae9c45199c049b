// Tests for the sphere coverings (paper §6.1) and the sphere-to-primitive distance kernels.
//
// The two postconditions of coverWithSpheres are checked directly, with an exact
// point-to-primitive signed distance written here independently of sphere_distance.hpp (the
// distance loops' formulas, tested against it at the end):
//   COVERAGE   dense random samples of the volume and of the boundary (faces, edges, rims,
//              corners added explicitly) each lie in some sphere (1e-12 slack);
//   PROTRUSION random points on every sphere surface, plus the points reached along the
//              primitive's face normals / axis / radial direction, are within tau of P.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "safeplan/geometry/shapes.hpp"
#include "safeplan/geometry/stl_file.hpp"
#include "safeplan/collision/sphere_cover.hpp"
#include "safeplan/collision/simd.hpp"
#include "safeplan/collision/sphere_distance.hpp"

namespace {

using safeplan::coverWithSpheres;
using safeplan::LocalSphere;
using safeplan::Shape;
using safeplan::ShapeType;
using Eigen::Vector3d;

constexpr double kSlack = 1e-12;
constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------
// Exact signed distance from a point to a primitive (negative inside), written from first
// principles: outside = distance to the nearest point of the shape, inside = minus the
// distance to the nearest boundary face.
// ---------------------------------------------------------------------------------------
double signedDistance(const Shape& s, const Vector3d& p) {
  switch (s.type) {
    case ShapeType::Sphere:
      return p.norm() - s.radius;
    case ShapeType::Box: {
      const Vector3d h = 0.5 * s.size;
      const Vector3d nearest = p.cwiseMax(-h).cwiseMin(h);
      if (nearest == p) {  // inside or on the boundary: depth = nearest face
        double depth = std::numeric_limits<double>::infinity();
        for (int i = 0; i < 3; ++i) depth = std::min(depth, h[i] - std::abs(p[i]));
        return -depth;
      }
      return (p - nearest).norm();
    }
    case ShapeType::Cylinder: {
      const double H = 0.5 * s.length;
      const double q = std::hypot(p.x(), p.y());
      const double az = std::abs(p.z());
      if (q <= s.radius && az <= H) return -std::min(s.radius - q, H - az);
      const double dq = std::max(q - s.radius, 0.0);
      const double dz = std::max(az - H, 0.0);
      return std::hypot(dq, dz);
    }
    case ShapeType::Capsule: {
      const double H = 0.5 * s.length;
      const Vector3d axisPoint(0.0, 0.0, std::clamp(p.z(), -H, H));
      return (p - axisPoint).norm() - s.radius;
    }
    case ShapeType::Convex:
      // The polytope's own (nearest triangle outside, nearest face plane inside); the
      // ConvexCover tests below check it against brute force on the planes and the vertices.
      return s.polytope->signedDistance(p);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

Vector3d randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vector3d v;
  do {
    v = Vector3d(g(rng), g(rng), g(rng));
  } while (v.norm() < 1e-9);
  return v.normalized();
}

// Points on the boundary, with the "hard" places (edges, rims, corners) given explicitly.
std::vector<Vector3d> boundarySamples(const Shape& s, std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> ang(0.0, 2.0 * kPi);
  std::vector<Vector3d> pts;
  switch (s.type) {
    case ShapeType::Sphere:
      for (int i = 0; i < n; ++i) pts.push_back(s.radius * randomUnit(rng));
      break;
    case ShapeType::Box: {
      const Vector3d h = 0.5 * s.size;
      for (int sx = -1; sx <= 1; sx += 2) {  // corners
        for (int sy = -1; sy <= 1; sy += 2) {
          for (int sz = -1; sz <= 1; sz += 2) pts.emplace_back(sx * h.x(), sy * h.y(), sz * h.z());
        }
      }
      for (int i = 0; i < n; ++i) {
        Vector3d p(u(rng) * h.x(), u(rng) * h.y(), u(rng) * h.z());
        const int axis = i % 3;
        p[axis] = (i % 2 ? 1.0 : -1.0) * h[axis];  // face point
        pts.push_back(p);
        Vector3d e = p;  // edge point: pin a second coordinate
        const int other = (axis + 1 + (i / 3) % 2) % 3;
        e[other] = ((i / 6) % 2 ? 1.0 : -1.0) * h[other];
        pts.push_back(e);
      }
      break;
    }
    case ShapeType::Cylinder: {
      const double H = 0.5 * s.length;
      for (int i = 0; i < n; ++i) {
        const double t = ang(rng);
        const Vector3d radial(std::cos(t), std::sin(t), 0.0);
        const double sign = i % 2 ? 1.0 : -1.0;
        pts.push_back(s.radius * radial + Vector3d(0, 0, sign * H));         // rim
        pts.push_back(s.radius * radial + Vector3d(0, 0, u(rng) * H));       // side
        const double rr = s.radius * std::sqrt(0.5 * (u(rng) + 1.0));
        pts.push_back(rr * radial + Vector3d(0, 0, sign * H));               // cap
      }
      pts.emplace_back(0, 0, H);
      pts.emplace_back(0, 0, -H);
      break;
    }
    case ShapeType::Capsule: {
      const double H = 0.5 * s.length;
      for (int i = 0; i < n; ++i) {
        const Vector3d d = randomUnit(rng);
        const double z = i % 3 == 0 ? u(rng) * H : (d.z() >= 0 ? H : -H);
        Vector3d p = s.radius * d;
        if (i % 3 == 0) p = s.radius * Vector3d(d.x(), d.y(), 0.0).normalized();
        p.z() += z;
        pts.push_back(p);
      }
      pts.emplace_back(0, 0, H + s.radius);
      pts.emplace_back(0, 0, -H - s.radius);
      break;
    }
    case ShapeType::Convex: {
      const auto& v = s.polytope->vertices();
      const auto& tris = s.polytope->triangles();
      pts.insert(pts.end(), v.begin(), v.end());  // corners
      std::uniform_real_distribution<double> u01(0.0, 1.0);
      std::uniform_int_distribution<std::size_t> pick(0, tris.size() - 1);
      for (int i = 0; i < n; ++i) {
        const auto& t = tris[pick(rng)];
        const Vector3d& a = v[static_cast<std::size_t>(t[0])];
        const Vector3d& b = v[static_cast<std::size_t>(t[1])];
        const Vector3d& c = v[static_cast<std::size_t>(t[2])];
        const double x = u01(rng), y = u01(rng);
        pts.push_back(a + x * (b - a));  // edge point
        const double r1 = std::sqrt(x);  // uniform in the triangle
        pts.push_back((1.0 - r1) * a + r1 * (1.0 - y) * b + r1 * y * c);  // face point
      }
      break;
    }
  }
  return pts;
}

// Uniform samples of the volume (rejection from the bounding box).
std::vector<Vector3d> volumeSamples(const Shape& s, std::mt19937_64& rng, int n) {
  std::vector<Vector3d> pts;
  if (s.type == ShapeType::Convex) {  // not necessarily about its origin (a mesh piece): its bounds
    const Vector3d lo = s.polytope->lower(), hi = s.polytope->upper();
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    while (static_cast<int>(pts.size()) < n) {
      const Vector3d p = lo + Vector3d(u01(rng), u01(rng), u01(rng)).cwiseProduct(hi - lo);
      if (signedDistance(s, p) <= 0.0) pts.push_back(p);
    }
    return pts;
  }
  const double b = s.boundingRadius();
  std::uniform_real_distribution<double> u(-b, b);
  while (static_cast<int>(pts.size()) < n) {
    const Vector3d p(u(rng), u(rng), u(rng));
    if (signedDistance(s, p) <= 0.0) pts.push_back(p);
  }
  return pts;
}

bool insideSomeSphere(const std::vector<LocalSphere>& spheres, const Vector3d& p) {
  for (const LocalSphere& c : spheres) {
    if ((p - c.center).norm() <= c.radius + kSlack) return true;
  }
  return false;
}

// Checks both postconditions; returns the number of violations (and reports the first few).
int checkContract(const Shape& s, double tau, std::uint64_t seed, int nBoundary = 4000,
                  int nVolume = 4000, int nPerSphere = 64) {
  const std::vector<LocalSphere> spheres = coverWithSpheres(s, tau);
  std::mt19937_64 rng(seed);
  int bad = 0;
  auto report = [&](const char* what, const Vector3d& p, double value) {
    if (++bad <= 5) {
      ADD_FAILURE() << what << " violated for " << safeplan::shapeTypeName(s.type) << " r=" << s.radius
                    << " L=" << s.length << " size=" << s.size.transpose() << " tau=" << tau
                    << " at (" << p.transpose() << ") value " << value;
    }
  };
  std::vector<Vector3d> pts = boundarySamples(s, rng, nBoundary);
  const std::vector<Vector3d> vol = volumeSamples(s, rng, nVolume);
  pts.insert(pts.end(), vol.begin(), vol.end());
  for (const Vector3d& p : pts) {
    if (!insideSomeSphere(spheres, p)) report("COVERAGE", p, signedDistance(s, p));
  }
  for (const LocalSphere& c : spheres) {
    std::vector<Vector3d> dirs;
    for (int i = 0; i < 3; ++i) {
      dirs.push_back(Vector3d::Unit(i));
      dirs.push_back(-Vector3d::Unit(i));
    }
    const Vector3d radial(c.center.x(), c.center.y(), 0.0);
    if (radial.norm() > 0.0) dirs.push_back(radial.normalized());
    for (int i = 0; i < nPerSphere; ++i) dirs.push_back(randomUnit(rng));
    for (const Vector3d& d : dirs) {
      const Vector3d p = c.center + c.radius * d;
      const double sd = signedDistance(s, p);
      if (sd > tau + kSlack) report("PROTRUSION", p, sd - tau);
    }
  }
  return bad;
}

const double kTaus[] = {0.005, 0.01, 0.02};

// Baxter's link cylinders (radius, length).
struct Cyl {
  double r, L;
};
const Cyl kBaxter[] = {{0.06, 0.2722}, {0.06, 0.12}, {0.06, 0.107}, {0.06, 0.273}, {0.06, 0.10},
                       {0.06, 0.088},  {0.06, 0.272}, {0.06, 0.10},  {0.06, 0.165}, {0.04, 0.0464}};

// ---------------------------------------------------------------------------------------
// The checker itself must be able to fail.
// ---------------------------------------------------------------------------------------
TEST(SphereCoverChecker, DetectsBrokenCoverings) {
  const Shape cyl = Shape::cylinder(0.06, 0.2);
  std::vector<LocalSphere> spheres = coverWithSpheres(cyl, 0.01);
  ASSERT_FALSE(spheres.empty());
  // Remove one sphere touching the rim: some rim sample must then be uncovered.
  const auto rimSphere = std::max_element(spheres.begin(), spheres.end(), [](const LocalSphere& a, const LocalSphere& b) {
    return std::abs(a.center.z()) + a.center.head<2>().norm() < std::abs(b.center.z()) + b.center.head<2>().norm();
  });
  const LocalSphere removed = *rimSphere;
  spheres.erase(rimSphere);
  const double t = std::atan2(removed.center.y(), removed.center.x());
  const Vector3d rimPoint(0.06 * std::cos(t), 0.06 * std::sin(t), removed.center.z() > 0 ? 0.1 : -0.1);
  EXPECT_FALSE(insideSomeSphere(spheres, rimPoint));
  // Inflating a sphere by 2 mm must break the protrusion bound.
  const LocalSphere big{removed.center, removed.radius + 0.002};
  double worst = -1.0;
  for (int i = 0; i < 3; ++i) {
    for (const double sgn : {1.0, -1.0}) {
      worst = std::max(worst, signedDistance(cyl, big.center + big.radius * sgn * Vector3d::Unit(i)));
    }
  }
  const Vector3d radial = Vector3d(big.center.x(), big.center.y(), 0).normalized();
  worst = std::max(worst, signedDistance(cyl, big.center + big.radius * radial));
  EXPECT_GT(worst, 0.01 + 1e-4);
}

// ---------------------------------------------------------------------------------------
// Contract on many shapes.
// ---------------------------------------------------------------------------------------
TEST(SphereCover, SphereIsExact) {
  const auto s = coverWithSpheres(Shape::sphere(0.3), 0.01);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].center, Vector3d::Zero());
  EXPECT_EQ(s[0].radius, 0.3);
}

TEST(SphereCover, BaxterCylinders) {
  std::uint64_t seed = 1;
  for (const double tau : kTaus) {
    for (const Cyl& c : kBaxter) {
      SCOPED_TRACE("r=" + std::to_string(c.r) + " L=" + std::to_string(c.L) + " tau=" + std::to_string(tau));
      EXPECT_EQ(checkContract(Shape::cylinder(c.r, c.L), tau, seed++), 0);
    }
  }
}

TEST(SphereCover, RandomCylinders) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> logu(std::log(0.002), std::log(0.3));
  std::uint64_t seed = 100;
  for (const double tau : kTaus) {
    for (int i = 0; i < 14; ++i) {
      const double r = std::exp(logu(rng));
      const double L = std::exp(logu(rng));
      SCOPED_TRACE("r=" + std::to_string(r) + " L=" + std::to_string(L) + " tau=" + std::to_string(tau));
      EXPECT_EQ(checkContract(Shape::cylinder(r, L), tau, seed++, 2000, 2000, 24), 0);
    }
  }
}

TEST(SphereCover, SpecialCylinders) {
  const Cyl cases[] = {
      {0.003, 0.5},   // r < tau: axis chain only
      {0.01, 0.002},  // thin disc, r ~ tau
      {0.06, 0.004},  // thin disc, r >> L
      {0.06, 0.02},   // short
      {0.06, 0.06},   // L = r
      {0.06, 0.12},   // L = 2r
      {0.06, 0.6},    // long
      {0.02, 0.3},    // r ~ 2 tau
      {0.024, 0.3},   // r ~ (1 + sqrt 2) tau
      {0.15, 0.2},    // wide
  };
  std::uint64_t seed = 500;
  for (const double tau : kTaus) {
    for (const Cyl& c : cases) {
      SCOPED_TRACE("r=" + std::to_string(c.r) + " L=" + std::to_string(c.L) + " tau=" + std::to_string(tau));
      EXPECT_EQ(checkContract(Shape::cylinder(c.r, c.L), tau, seed++, 3000, 2000, 24), 0);
    }
  }
}

TEST(SphereCover, Boxes) {
  std::vector<Vector3d> sizes = {{0.1, 0.1, 0.1},    {0.2, 0.05, 0.3},  {0.001, 0.2, 0.2},
                                 {0.3, 0.002, 0.01}, {0.02, 0.02, 0.5}, {0.004, 0.004, 0.004},
                                 {0.12, 0.08, 0.06}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> logu(std::log(0.003), std::log(0.25));
  for (int i = 0; i < 8; ++i) sizes.emplace_back(std::exp(logu(rng)), std::exp(logu(rng)), std::exp(logu(rng)));
  std::uint64_t seed = 900;
  for (const double tau : kTaus) {
    for (const Vector3d& sz : sizes) {
      EXPECT_EQ(checkContract(Shape::box(sz), tau, seed++, 2000, 2000, 24), 0);
    }
  }
}

TEST(SphereCover, Capsules) {
  const Cyl cases[] = {{0.05, 0.3}, {0.003, 0.2}, {0.1, 0.001}, {0.02, 0.015}, {0.06, 0.02}, {0.2, 0.5}};
  std::uint64_t seed = 1300;
  for (const double tau : kTaus) {
    for (const Cyl& c : cases) {
      EXPECT_EQ(checkContract(Shape::capsule(c.r, c.L), tau, seed++), 0);
    }
  }
}

TEST(SphereCover, Spheres) {
  std::uint64_t seed = 1700;
  for (const double tau : kTaus) {
    for (const double r : {0.001, 0.05, 0.4}) EXPECT_EQ(checkContract(Shape::sphere(r), tau, seed++), 0);
  }
}

TEST(SphereCover, Deterministic) {
  for (const Shape& s : {Shape::cylinder(0.06, 0.2722), Shape::box(Vector3d(0.1, 0.2, 0.05)),
                         Shape::capsule(0.05, 0.2)}) {
    const auto a = coverWithSpheres(s, 0.01);
    const auto b = coverWithSpheres(s, 0.01);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].center, b[i].center);
      EXPECT_EQ(a[i].radius, b[i].radius);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Count regression for Baxter's cylinders at tau = 0.01 (the distance hot loop is linear in
// the count). A change that inflates any of these fails.
// ---------------------------------------------------------------------------------------
TEST(SphereCover, BaxterCountRegression) {
  struct Expect {
    double r, L;
    std::size_t maxCount;
  };
  const Expect cases[] = {{0.06, 0.2722, 29}, {0.06, 0.12, 27}, {0.06, 0.107, 29}, {0.06, 0.273, 29},
                          {0.06, 0.10, 29},   {0.06, 0.088, 30}, {0.06, 0.272, 29}, {0.06, 0.165, 28},
                          {0.04, 0.0464, 17}};
  for (const Expect& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t n = coverWithSpheres(Shape::cylinder(c.r, c.L), 0.01).size();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ count    ] cylinder r=%.3f L=%.4f tau=0.01: %zu spheres (%.2f ms)\n", c.r, c.L, n, ms);
    EXPECT_LE(n, c.maxCount) << "r=" << c.r << " L=" << c.L;
  }
  std::size_t total = 0;
  for (const double L : {0.2722, 0.12, 0.107, 0.273, 0.10, 0.088, 0.272, 0.10, 0.165}) {
    total += coverWithSpheres(Shape::cylinder(0.06, L), 0.01).size();
  }
  total += coverWithSpheres(Shape::cylinder(0.04, 0.0464), 0.01).size();
  std::printf("[ count    ] Baxter right arm, 10 cylinders, tau=0.01: %zu spheres\n", total);
  EXPECT_LE(total, 29u + 27 + 29 + 29 + 29 + 30 + 29 + 29 + 28 + 17);
}

// ---------------------------------------------------------------------------------------
// Convex polytopes (issue 12: URDF collision meshes).
// ---------------------------------------------------------------------------------------
struct NamedPolytope {
  std::string name;
  std::shared_ptr<const safeplan::ConvexPolytope> polytope;
};

std::vector<NamedPolytope> testPolytopes() {
  using safeplan::ConvexPolytope;
  std::vector<NamedPolytope> out;
  std::vector<Vector3d> cube;
  for (int i = 0; i < 8; ++i) cube.emplace_back(i & 1 ? 0.06 : -0.06, i & 2 ? 0.06 : -0.06, i & 4 ? 0.06 : -0.06);
  out.push_back({"cube 12 cm", ConvexPolytope::hullOf(cube)});
  out.push_back({"tetrahedron", ConvexPolytope::hullOf({{0.0, 0.0, 0.0}, {0.2, 0.0, 0.0}, {0.05, 0.15, 0.0},
                                                        {0.07, 0.05, 0.12}})});
  // A thin slab, turned about two axes so that no face is along a cell's.
  const Eigen::Matrix3d turn =
      (Eigen::AngleAxisd(0.4, Vector3d::UnitZ()) * Eigen::AngleAxisd(0.3, Vector3d::UnitX())).toRotationMatrix();
  std::vector<Vector3d> slab;
  for (int i = 0; i < 8; ++i) {
    slab.push_back(Vector3d(0.1, 0.05, 0.0) + turn * Vector3d(i & 1 ? 0.15 : -0.15, i & 2 ? 0.1 : -0.1, i & 4 ? 0.003 : -0.003));
  }
  out.push_back({"slab 30x20x0.6 cm", ConvexPolytope::hullOf(slab)});
  std::mt19937_64 rng(30);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<Vector3d> cloud;
  for (int i = 0; i < 30; ++i) cloud.emplace_back(u(rng), 1.5 * u(rng), 0.7 * u(rng));
  out.push_back({"hull of 30 random points", ConvexPolytope::hullOf(cloud)});
  const std::string meshes = std::string(SAFEPLAN_SOURCE_DIR) + "/../shared/reference/baxter/vamp-model/meshes/";
  for (const char* piece : {"torso/base_link_collision_1", "torso/base_link_collision_2", "torso/base_link_collision_3",
                            "torso/base_link_collision_6", "torso/base_link_collision_7", "base/pedestal_link_collision_1",
                            "base/pedestal_link_collision_2"}) {
    out.push_back({piece, ConvexPolytope::hullOf(safeplan::readStlFile(meshes + piece + ".stl"))});
  }
  return out;
}

// The polytope's signed distance, which the checks above rely on, against brute force: a point
// inside is at minus the smallest plane gap; a point outside at most as far as every vertex,
// and no nearer than any face plane.
TEST(ConvexCover, SignedDistanceOfTheTestPolytopes) {
  std::mt19937_64 rng(12);
  for (const NamedPolytope& np : testPolytopes()) {
    const auto& p = *np.polytope;
    const Vector3d span = p.upper() - p.lower();
    std::uniform_real_distribution<double> u(-0.3, 1.3);
    for (int i = 0; i < 500; ++i) {
      const Vector3d x = p.lower() + Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(span);
      const double sd = p.signedDistance(x);
      double plane = -std::numeric_limits<double>::infinity(), vertex = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < p.planeNormals().size(); ++k) plane = std::max(plane, p.planeNormals()[k].dot(x) - p.planeOffsets()[k]);
      for (const Vector3d& v : p.vertices()) vertex = std::min(vertex, (v - x).norm());
      if (plane <= 0.0) {
        EXPECT_EQ(sd, plane) << np.name;
      } else {
        EXPECT_GE(sd, plane) << np.name;
        EXPECT_LE(sd, vertex + 1e-12) << np.name;
      }
    }
  }
}

TEST(ConvexCover, ContractOnTestPolytopesAndBaxtersShell) {
  std::uint64_t seed = 2100;
  for (const NamedPolytope& np : testPolytopes()) {
    const Shape s = Shape::convex(np.polytope);
    for (const double tau : kTaus) {
      SCOPED_TRACE(np.name + " tau=" + std::to_string(tau));
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<LocalSphere> spheres = coverWithSpheres(s, tau);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      std::printf("[ count    ] convex %-32s (%3zu vertices, %3zu planes) tau=%.3f: %4zu spheres (%.1f ms)\n",
                  np.name.c_str(), np.polytope->vertices().size(), np.polytope->planeNormals().size(), tau,
                  spheres.size(), ms);
      ASSERT_FALSE(spheres.empty());
      // PROTRUSION exactly: a ball's farthest point from a convex set is at sd(c) + rho (c
      // outside: dist + rho; c inside at depth d: rho - d, the protrusion lemma).
      for (const LocalSphere& c : spheres) {
        EXPECT_LE(np.polytope->signedDistance(c.center) + c.radius, tau + 1e-9) << c.center.transpose();
      }
      // COVERAGE (and the sampled protrusion) by the common checker.
      EXPECT_EQ(checkContract(s, tau, seed++, 3000, 3000, 16), 0);
      // Memoized: the same spheres again.
      const std::vector<LocalSphere> again = coverWithSpheres(Shape::convex(np.polytope), tau);
      ASSERT_EQ(again.size(), spheres.size());
      for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i].center, spheres[i].center);
    }
  }
}

// The checker fails a cover of a polytope with a sphere removed (some vertex or face point
// is then uncovered, a sphere being needed where nothing else reaches: the one holding a
// vertex the fewest spheres hold).
TEST(ConvexCover, CheckerDetectsAMissingSphere) {
  const auto poly = testPolytopes()[1].polytope;  // the tetrahedron
  std::vector<LocalSphere> spheres = coverWithSpheres(Shape::convex(poly), 0.01);
  const Vector3d vertex = poly->vertices()[0];
  std::vector<LocalSphere> rest;
  for (const LocalSphere& c : spheres) {
    if ((vertex - c.center).norm() > c.radius + kSlack) rest.push_back(c);
  }
  ASSERT_LT(rest.size(), spheres.size());
  EXPECT_FALSE(insideSomeSphere(rest, vertex));
}

TEST(SphereCover, CapsuleAndBoxCounts) {
  // Capsule chain: 1 + ceil((L - 2 tau) / (2 sqrt(2 r tau + tau^2))).
  EXPECT_EQ(coverWithSpheres(Shape::capsule(0.05, 0.3), 0.01).size(), 1u + 5u);
  EXPECT_EQ(coverWithSpheres(Shape::capsule(0.05, 0.015), 0.01).size(), 1u);
  // A box no larger than what one sphere may cover.
  EXPECT_EQ(coverWithSpheres(Shape::box(Vector3d(0.004, 0.004, 0.004)), 0.01).size(), 1u);
}

// ---------------------------------------------------------------------------------------
// Invalid arguments.
// ---------------------------------------------------------------------------------------
TEST(SphereCover, InvalidArgumentsThrow) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Shape cyl = Shape::cylinder(0.06, 0.2);
  for (const double tau : {0.0, -0.01, nan, inf}) {
    EXPECT_THROW(coverWithSpheres(cyl, tau), std::invalid_argument) << tau;
  }
  EXPECT_THROW(Shape::sphere(0.0), std::invalid_argument);
  EXPECT_THROW(Shape::sphere(-1.0), std::invalid_argument);
  EXPECT_THROW(Shape::sphere(nan), std::invalid_argument);
  EXPECT_THROW(Shape::cylinder(0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(Shape::cylinder(inf, 0.1), std::invalid_argument);
  EXPECT_THROW(Shape::capsule(0.1, -0.1), std::invalid_argument);
  EXPECT_THROW(Shape::box(Vector3d(0.1, 0.0, 0.1)), std::invalid_argument);
  EXPECT_THROW(Shape::box(Vector3d(0.1, 0.1, nan)), std::invalid_argument);
  Shape hand;  // built without a factory
  hand.type = ShapeType::Cylinder;
  hand.radius = 0.05;
  hand.length = 0.0;
  EXPECT_THROW(coverWithSpheres(hand, 0.01), std::invalid_argument);
}

TEST(Shapes, NamesAndBoundingRadius) {
  EXPECT_STREQ(safeplan::shapeTypeName(ShapeType::Box), "box");
  EXPECT_STREQ(safeplan::shapeTypeName(ShapeType::Sphere), "sphere");
  EXPECT_STREQ(safeplan::shapeTypeName(ShapeType::Cylinder), "cylinder");
  EXPECT_STREQ(safeplan::shapeTypeName(ShapeType::Capsule), "capsule");
  EXPECT_DOUBLE_EQ(Shape::box(Vector3d(2, 4, 4)).boundingRadius(), 3.0);
  EXPECT_DOUBLE_EQ(Shape::sphere(0.5).boundingRadius(), 0.5);
  EXPECT_DOUBLE_EQ(Shape::cylinder(3, 8).boundingRadius(), 5.0);
  EXPECT_DOUBLE_EQ(Shape::capsule(0.5, 2).boundingRadius(), 1.5);
}

// ---------------------------------------------------------------------------------------
// The per-shape formulas of the distance loops (sphere_distance.hpp) vs the exact signed
// distance of the centre minus the radius: with the depth inside (Inside::Depth: the
// double-precision loop, its recheck of near pairs and the bounds) and, in single precision,
// as the obstacle lanes evaluate them (Inside::Zero: a centre inside counts as 0).
// ---------------------------------------------------------------------------------------
namespace sd = safeplan::sphere_distance;

// One shape's formula for a sphere (centre c, radius) in double precision with the depth
// inside, and in single precision as the lanes evaluate it.
template <template <sd::Inside> class S>
std::pair<double, float> formulas(const Vector3d& c, double radius, double a, double b, double cc) {
  const auto f = [](double v) { return static_cast<float>(v); };
  return {sd::sphereTo<S<sd::Inside::Depth>>(c.x(), c.y(), c.z(), radius, a, b, cc),
          sd::sphereTo<S<sd::Inside::Zero>>(f(c.x()), f(c.y()), f(c.z()), f(radius), f(a), f(b), f(cc))};
}

TEST(SphereDistance, KernelsMatchExactSignedDistance) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> size(0.01, 0.5);
  std::uniform_real_distribution<double> rad(0.0, 0.2);
  for (int i = 0; i < 2000; ++i) {
    const Vector3d boxSize(size(rng), size(rng), size(rng));
    const double r = size(rng), L = size(rng), radius = rad(rng);
    const Shape shapes[] = {Shape::box(boxSize), Shape::sphere(r), Shape::cylinder(r, L), Shape::capsule(r, L)};
    for (const Shape& s : shapes) {
      const double b = s.boundingRadius();
      // Half the centres inside the shape (uniform), half anywhere in a larger box.
      Vector3d c;
      if (i % 2 == 0) {
        c = volumeSamples(s, rng, 1)[0];
      } else {
        std::uniform_real_distribution<double> u(-2.0 * b, 2.0 * b);
        c = Vector3d(u(rng), u(rng), u(rng));
      }
      double got = 0.0;
      float lane = 0.0f;
      switch (s.type) {
        case ShapeType::Box:
          std::tie(got, lane) = formulas<sd::Box>(c, radius, 0.5 * s.size.x(), 0.5 * s.size.y(), 0.5 * s.size.z());
          break;
        case ShapeType::Sphere:
          std::tie(got, lane) = formulas<sd::Sphere>(c, radius, s.radius, 0.0, 0.0);
          break;
        case ShapeType::Cylinder:
          std::tie(got, lane) = formulas<sd::Cylinder>(c, radius, s.radius, 0.5 * s.length, 0.0);
          break;
        case ShapeType::Capsule:
          std::tie(got, lane) = formulas<sd::Capsule>(c, radius, s.radius, 0.5 * s.length, 0.0);
          break;
        case ShapeType::Convex:
          break;  // not in shapes[]: a convex distance is ConvexPolytope::signedDistance itself
      }
      EXPECT_NEAR(got, signedDistance(s, c) - radius, 1e-12)
          << safeplan::shapeTypeName(s.type) << " centre " << c.transpose();
      // The lanes: a centre inside a box or a cylinder at distance 0 (the engine redoes those
      // pairs in double precision); signed for spheres and capsules.
      const bool clamped = s.type == ShapeType::Box || s.type == ShapeType::Cylinder;
      const double lane_expected = clamped ? std::max(signedDistance(s, c), 0.0) : signedDistance(s, c);
      EXPECT_NEAR(lane, lane_expected - radius, 1e-5) << safeplan::shapeTypeName(s.type) << " centre " << c.transpose();
    }
  }
}

// The same formulas on the vector types of the loops (simd.hpp: 4 doubles, 8 floats), lane
// by lane against the scalar instantiation: the vector operations agree with the scalar ones.
// Only where the build has AVX: without it GCC warns (-Wpsabi, which the tests keep as an
// error) that 32-byte vectors would be passed with another ABI, a note the collision library
// itself silences.
#if defined(__AVX__)
TEST(SphereDistance, VectorTypesAgreeWithTheScalarFormulas) {
  namespace simd = safeplan::simd;
  std::mt19937_64 rng(2025);
  std::uniform_real_distribution<double> u(-0.6, 0.6), size(0.01, 0.5);
  for (int trial = 0; trial < 200; ++trial) {
    const double a = size(rng), b = size(rng), c = size(rng);
    double x[8], y[8], z[8];
    float xf[8], yf[8], zf[8];
    for (int l = 0; l < 8; ++l) {
      x[l] = u(rng), y[l] = u(rng), z[l] = u(rng);
      xf[l] = static_cast<float>(x[l]), yf[l] = static_cast<float>(y[l]), zf[l] = static_cast<float>(z[l]);
    }
    const auto check = [&](auto depth, auto zero, const char* name) {
      using Depth = decltype(depth);
      using Zero = decltype(zero);
      const simd::D4 ad = simd::splat<simd::D4>(a), bd = simd::splat<simd::D4>(b), cd = simd::splat<simd::D4>(c);
      const simd::D4 vd = Depth::distance(Depth::key(simd::load<simd::D4>(x), simd::load<simd::D4>(y),
                                                     simd::load<simd::D4>(z), ad, bd, cd),
                                          ad, bd, cd);
      const float af = static_cast<float>(a), bf = static_cast<float>(b), cf = static_cast<float>(c);
      const simd::F8 a8 = simd::splat<simd::F8>(af), b8 = simd::splat<simd::F8>(bf), c8 = simd::splat<simd::F8>(cf);
      const simd::F8 vf = Zero::distance(Zero::key(simd::load<simd::F8>(xf), simd::load<simd::F8>(yf),
                                                   simd::load<simd::F8>(zf), a8, b8, c8),
                                         a8, b8, c8);
      for (int l = 0; l < 4; ++l) {
        EXPECT_NEAR(vd[l], Depth::distance(Depth::key(x[l], y[l], z[l], a, b, c), a, b, c), 1e-15) << name;
      }
      for (int l = 0; l < 8; ++l) {
        EXPECT_NEAR(vf[l], Zero::distance(Zero::key(xf[l], yf[l], zf[l], af, bf, cf), af, bf, cf), 1e-6) << name;
      }
    };
    check(sd::Box<>{}, sd::Box<sd::Inside::Zero>{}, "box");
    check(sd::Sphere<>{}, sd::Sphere<sd::Inside::Zero>{}, "sphere");
    check(sd::Cylinder<>{}, sd::Cylinder<sd::Inside::Zero>{}, "cylinder");
    check(sd::Capsule<>{}, sd::Capsule<sd::Inside::Zero>{}, "capsule");
  }
}
#endif

}  // namespace
