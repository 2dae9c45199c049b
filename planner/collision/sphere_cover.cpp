// Sphere coverings of primitives (paper §6.1).
//
// Contract (see sphere_cover.hpp): for a primitive P and tolerance tau > 0 we return spheres
// with (1) COVERAGE: P is contained in their union, and (2) PROTRUSION: every point of every
// sphere is within tau of P. Then for any obstacle O,
//   dist(P, O) - tau <= dist(spheres, O) <= dist(P, O).
//
// Protrusion lemma (used by every construction below). P is convex. For a centre c inside P
// at depth d = dist(c, boundary of P), the largest protrusion of the ball B(c, rho) is exactly
// rho - d: dist(x, P) = max over unit normals n of (n.x - h_P(n)) (h_P = support function),
// so max_{|x-c|<=rho} dist(x, P) = rho + max_n (n.c - h_P(n)) = rho - d. Hence a ball centred
// at depth d may have radius rho = d + tau, and no larger. Every sphere we emit has its
// centre inside P and radius tau + (a lower bound of) its depth, so (2) holds by
// construction; the constructions differ only in how they certify (1).
//
// The number of spheres matters (the distance hot loop is linear in it), so each shape
// searches a documented construction family for the smallest count. Every cylinder
// candidate is certified by an exact coverage test (below) or by an explicit cell argument
// before it is accepted, so the search heuristics can never break the contract.
#include "safeplan/collision/sphere_cover.hpp"
#include "safeplan/base/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace safeplan {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// Sphere: the sphere itself (exact, zero protrusion).
// ---------------------------------------------------------------------------------------

// ---------------------------------------------------------------------------------------
// Capsule (radius r, segment z in [-L/2, L/2]).
// Family: a chain of n spheres of radius r + tau centred on the segment (depth exactly r, so
// protrusion exactly tau), equally spaced between z = +-(L/2 - t) with t = min(tau, L/2) and
// spacing <= 2k, k = sqrt((r+tau)^2 - r^2).
// Coverage: let x be in the capsule and p its nearest segment point (|x-p| <= r). If p is
// interior to the segment, x - p is perpendicular to the axis and some centre c lies within
// axial distance k of p (inside the chain span) or within t <= tau (beyond it). In the first
// case |x-c|^2 = |x-p|^2 + |p-c|^2 <= r^2 + k^2 = (r+tau)^2; in the second, and when p is an
// end point (x in a hemispherical cap), |x-c| <= |x-p| + |p-c| <= r + tau. The count
// n = 1 + ceil((L - 2t) / 2k) is the minimum for spheres centred on the axis.
// ---------------------------------------------------------------------------------------
std::vector<LocalSphere> coverCapsule(double r, double length, double tau) {
  const double half = 0.5 * length;
  const double rho = r + tau;
  const double k = std::sqrt(tau * (2.0 * r + tau));
  const double t = std::min(tau, half);
  const double span = 2.0 * (half - t);
  std::size_t n = 1;
  if (span > 0.0) {
    n = 1 + static_cast<std::size_t>(std::ceil(span / (2.0 * k) * (1.0 - 1e-12)));
    while (span / static_cast<double>(n - 1) > 2.0 * k) ++n;  // guard the rounding above
  }
  std::vector<LocalSphere> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double z = n == 1 ? 0.0 : -(half - t) + span * static_cast<double>(i) / static_cast<double>(n - 1);
    out[i].center = Eigen::Vector3d(0.0, 0.0, z);
    out[i].radius = rho;
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Box (half extents h_x, h_y, h_z).
// Family: a rectangular grid of n_x * n_y * n_z equal spheres. Along an axis with n_i = 1
// the single layer sits at 0 (depth h_i along that axis, worst offset u_i = h_i). With
// n_i >= 2 the layers are equally spaced between +-(h_i - e) (depth >= e; worst offset
// u_i = max(e, (h_i - e) / (n_i - 1)), the first term at the faces, the second half the
// spacing). Depth of every centre >= d = min(e over multi-layer axes, h_i over single-layer
// axes), and the radius is rho = tau + d (protrusion lemma).
// Coverage: each coordinate of a box point is within u_i of some layer coordinate, so the
// grid centre chosen per axis is within sqrt(sum u_i^2) <= rho. We search e and the layer
// counts for the smallest product.
// ---------------------------------------------------------------------------------------
std::vector<LocalSphere> coverBox(const Eigen::Vector3d& size, double tau) {
  const double h[3] = {0.5 * size.x(), 0.5 * size.y(), 0.5 * size.z()};
  const double hmax = std::max({h[0], h[1], h[2]});
  const double slack = 1e-9;  // relative: sum u^2 <= rho^2 (1 - slack)

  auto offset = [&](int axis, long n, double e) {
    return n == 1 ? h[axis] : std::max(e, (h[axis] - e) / static_cast<double>(n - 1));
  };

  // Candidate face depths: a uniform grid, plus the breakpoints e = h_i / n where the
  // face offset equals the half spacing (optimal uniform grids), plus e = h_i.
  std::vector<double> es;
  constexpr int kGrid = 200;
  for (int i = 1; i <= kGrid; ++i) es.push_back(hmax * i / kGrid);
  for (int axis = 0; axis < 3; ++axis) {
    for (int n = 1; n <= 64; ++n) es.push_back(h[axis] / n);
  }
  std::sort(es.begin(), es.end());
  es.erase(std::unique(es.begin(), es.end()), es.end());

  long best = std::numeric_limits<long>::max();
  long bn[3] = {1, 1, 1};
  double be = 0.0;
  for (const double e : es) {
    for (long nx = 1; nx <= best; ++nx) {
      if (nx >= 2 && e > h[0]) break;
      const double ux = offset(0, nx, e);
      const double dx = nx == 1 ? h[0] : e;
      for (long ny = 1; nx * ny <= best; ++ny) {
        if (ny >= 2 && e > h[1]) break;
        const double uy = offset(1, ny, e);
        const double dxy = std::min(dx, ny == 1 ? h[1] : e);
        auto consider = [&](long nz) {
          const double uz = offset(2, nz, e);
          const double d = std::min(dxy, nz == 1 ? h[2] : e);
          const double rho = tau + d;
          const long count = nx * ny * nz;
          if (ux * ux + uy * uy + uz * uz <= rho * rho * (1.0 - slack) && count < best) {
            best = count;
            bn[0] = nx, bn[1] = ny, bn[2] = nz;
            be = e;
            return true;
          }
          return false;
        };
        if (!consider(1) && e <= h[2]) {
          const double rho = tau + std::min(dxy, e);
          const double rem = rho * rho * (1.0 - slack) - ux * ux - uy * uy;
          if (rem > e * e) {
            const double u = std::sqrt(rem);
            const long nz0 = 1 + std::max(1L, static_cast<long>(std::ceil((h[2] - e) / u)));
            for (long nz = nz0; nz <= nz0 + 2 && nx * ny * nz < best; ++nz) {
              if (consider(nz)) break;
            }
          }
        }
        if (ny >= 2 && (h[1] - e) / static_cast<double>(ny - 1) <= e) break;
      }
      if (nx >= 2 && (h[0] - e) / static_cast<double>(nx - 1) <= e) break;
    }
  }

  // Materialise the grid.
  double d = kInf;
  std::vector<double> coords[3];
  for (int axis = 0; axis < 3; ++axis) {
    const long n = bn[axis];
    if (n == 1) {
      coords[axis].push_back(0.0);
      d = std::min(d, h[axis]);
    } else {
      const double extent = h[axis] - be;
      for (long i = 0; i < n; ++i) {
        coords[axis].push_back(-extent + 2.0 * extent * static_cast<double>(i) / static_cast<double>(n - 1));
      }
      d = std::min(d, be);
    }
  }
  std::vector<LocalSphere> out;
  out.reserve(static_cast<std::size_t>(best));
  for (const double x : coords[0]) {
    for (const double y : coords[1]) {
      for (const double z : coords[2]) {
        LocalSphere s;
        s.center = Eigen::Vector3d(x, y, z);
        s.radius = tau + d;
        out.push_back(s);
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Cylinder (radius r, half length H, axis z).
//
// Building block: a RING (m, a, z) = m spheres centred at radius a, height z, angles 2*pi*k/m
// (m = 1 means a single sphere on the axis, a = 0), all of radius rho = tau + depth with the
// exact cylinder depth min(r - a, H - |z|) (protrusion lemma).
//
// Footprint lemma (the coverage certificate). A point at radius s, height z' and angular
// distance psi <= pi/m from the nearest sphere of the ring is at squared distance
// s^2 + a^2 - 2 s a cos(psi) + (z'-z)^2 from it, increasing in psi. So the ring covers the
// whole circle (s, z') iff that holds for psi = pi/m, i.e. iff
//     (s - a cos(pi/m))^2 + (z' - z)^2 <= rho^2 - a^2 sin^2(pi/m).
// In the meridian half plane (s >= 0, z') the ring therefore covers exactly the solid of
// revolution of a DISK with centre (a cos(pi/m), z) and radius sqrt(rho^2 - a^2 sin^2(pi/m)).
// The cylinder is covered by a set of rings iff the meridian rectangle [0, r] x [-H, H] is
// covered by their footprint disks (exact for this family: coverage that relies on two
// rings' angular phases is not counted, which is only conservative).
//
// Exact rectangle test (meridianCovered): at height z' each disk covers an s-interval; the
// rectangle row is covered iff the union of the intervals contains [0, r]. The interval end
// points and the constants 0 and r can only change their order at finitely many critical
// heights (disk tops and bottoms, crossings of a circle with s = 0 or s = r, pairwise circle
// intersections), so coverage is constant on each open interval between critical heights;
// testing every critical height and one height in each interval is exact (the covered set is
// closed). Disks are shrunk by a margin of 1e-9 * max(r, H) so the certificate survives
// rounding.
//
// Family searched (cheapest certified candidate wins):
//  (A) rim ring pair + axis chain ("long" cylinders). A ring (m1, r - delta, +-(H - e)) near
//      each cap covers the rim; the first axis sphere at distance y1 in [r, r + tau] from the
//      cap (radius r + tau) covers the cap centre and, together with the ring, the end zone
//      [0, y1 + k] (k = sqrt((r+tau)^2 - r^2)): with two disks, covering the boundary of that
//      meridian rectangle suffices (the complement of two disks is connected, so an
//      uncovered interior point would connect to an uncovered boundary point), which gives the
//      closed-form conditions (ring's cap chord reaches the ball's cap chord, ring's side chord
//      reaches y1 - k) used to maximise the end zone. Interior axis spheres (depth r, radius
//      r + tau) then each cover a full slab of thickness 2k, equally spaced. For every m1 the
//      ring geometry (delta, e) is optimised on a refined grid; the count is
//      2 m1 + (number of axis spheres).
//  (B) rim ring pair (or one rim ring at z = 0 for thin disks) + a small core ("short"
//      cylinders, L < ~2(r + k), where the rings' depth is limited by the other cap): no core,
//      one axis sphere at z = 0, two axis spheres at +-zb, a ring (m3 <= 8) at z = 0, or such a
//      ring plus an axis sphere. Rim rings are taken from the Pareto front of (cap reach, side
//      reach); each candidate is certified by the exact rectangle test. Candidates are tried
//      in order of increasing count.
//  (C) axis chain only (thin cylinders, r <= (1 + sqrt 2) tau): n equal slabs, sphere k covers
//      its slab [z_k - L/2n, z_k + L/2n] iff r^2 + (L/2n)^2 <= rho_k^2 (the corners of the
//      meridian cell lie in its disk).
//  (D) fallback, always valid (e.g. short cylinders with large r / tau): a meridian grid of
//      equal spheres. With face depth e = min(c tau, r, H), c in {1, 1.5} (the cheaper wins),
//      rho = tau + e, u = 0.6 rho: equally spaced height layers (half spacing and face offset
//      <= u) and rings at radii a_k = k (r - e) / K (half cell <= u, outer cell offset
//      e <= u), each ring with the smallest m whose footprint disk contains its whole meridian
//      cell (the 4 corners; possible because the cell half diagonal is <= 0.85 rho < rho).
//  (A2) as (A) with a second, inner cap ring pair between the rim ring and the first axis
//      sphere (fixed at depth r): for long cylinders where r / tau is too large for one ring.
// ---------------------------------------------------------------------------------------

struct Ring {
  int m = 1;
  double a = 0.0;
  double z = 0.0;
  double rho = 0.0;
};

struct Disk2 {
  double s = 0.0;
  double z = 0.0;
  double R = 0.0;
};

std::size_t sphereCount(const std::vector<Ring>& rings) {
  std::size_t n = 0;
  for (const Ring& g : rings) n += static_cast<std::size_t>(g.m);
  return n;
}

class CylinderCoverer {
 public:
  CylinderCoverer(double r, double length, double tau)
      : r_(r), H_(0.5 * length), L_(length), tau_(tau), mu_(1e-9 * std::max(r, 0.5 * length)) {}

  std::vector<Ring> solve() {
    std::vector<Ring> best = fallbackGrid();
    std::size_t bestCount = sphereCount(best);
    auto offer = [&](std::vector<Ring>&& cand, bool certified) {
      const std::size_t n = sphereCount(cand);
      if (n < bestCount && (certified || covered(cand))) {
        best = std::move(cand);
        bestCount = n;
      }
    };
    {
      std::vector<Ring> c;
      if (axisChain(&c)) offer(std::move(c), true);
    }
    // (A): larger rim rings only pay off for a few steps past the first feasible one.
    int firstFeasible = 0;
    for (int m1 = 2; 2 * static_cast<std::size_t>(m1) < bestCount && m1 <= maxRimCount(); ++m1) {
      if (firstFeasible > 0 && m1 > firstFeasible + 6) break;
      std::vector<Ring> c;
      if (longPlan(m1, &c)) {
        if (firstFeasible == 0) firstFeasible = m1;
        offer(std::move(c), false);
      }
    }
    if (firstFeasible == 0) {
      std::vector<Ring> c;
      if (longPlanTwoRings(bestCount, &c)) offer(std::move(c), false);
    }
    shortSearch(&best, &bestCount);
    return best;
  }

 private:
  double depth(double a, double z) const { return std::min(r_ - a, H_ - std::abs(z)); }

  Ring makeRing(int m, double a, double z) const {
    Ring g;
    g.m = m;
    g.a = m == 1 ? 0.0 : a;
    g.z = z;
    g.rho = tau_ + depth(g.a, z);
    return g;
  }

  // sin(pi/m) and cos(pi/m), computed once per ring size m and kept: the searches below take
  // the footprints of rings of a few dozen sizes several hundred thousand times per cylinder,
  // and those two calls were most of the time of building a cover (issue 11). The values are
  // the very ones std::sin and std::cos return, so the covers are bit for bit what they were.
  struct Trig {
    double sin = 0.0, cos = 0.0;
    bool known = false;
  };
  const Trig& trigOf(int m) const {
    const auto i = static_cast<std::size_t>(m);
    if (i >= trig_.size()) trig_.resize(i + 1);
    Trig& t = trig_[i];
    if (!t.known) t = Trig{std::sin(kPi / m), std::cos(kPi / m), true};
    return t;
  }

  bool footprint(const Ring& g, Disk2* d) const {
    if (g.m == 1) {
      *d = Disk2{0.0, g.z, g.rho};
      return true;
    }
    const Trig& t = trigOf(g.m);
    const double sn = g.a * t.sin;
    const double R2 = g.rho * g.rho - sn * sn;
    if (!(R2 > 0.0)) return false;
    *d = Disk2{g.a * t.cos, g.z, std::sqrt(R2)};
    return true;
  }

  // Whether the union of the disks covers the row [0, r] at height z.
  bool rowCovered(double z) const {
    iv_.clear();
    for (const Disk2& k : disks_) {
      const double dz = z - k.z;
      const double w2 = k.R * k.R - dz * dz;
      if (w2 < 0.0) continue;
      const double w = std::sqrt(w2);
      if (k.s + w < 0.0 || k.s - w > r_) continue;
      iv_.emplace_back(k.s - w, k.s + w);
    }
    std::sort(iv_.begin(), iv_.end());
    double reach = 0.0;
    for (const auto& p : iv_) {
      if (p.first > reach) return false;
      reach = std::max(reach, p.second);
      if (reach >= r_) return true;
    }
    return false;
  }

  // Exact test that the footprints of `rings` cover the meridian rectangle [0,r] x [-H,H].
  bool covered(const std::vector<Ring>& rings) const { return coveredBand(rings, -H_, H_); }

  // Exact test that the footprints of `rings` cover the meridian rectangle [0,r] x [z0,z1].
  bool coveredBand(const std::vector<Ring>& rings, double z0, double z1) const {
    disks_.clear();
    for (const Ring& g : rings) {
      if (depth(g.a, g.z) < 0.0 || g.rho > tau_ + depth(g.a, g.z)) return false;  // contract (2)
      Disk2 d;
      if (footprint(g, &d) && d.R > mu_) {
        d.R -= mu_;
        disks_.push_back(d);
      }
    }
    crit_.assign({z0, z1});
    auto add = [&](double z) {
      if (z > z0 && z < z1) crit_.push_back(z);
    };
    for (std::size_t i = 0; i < disks_.size(); ++i) {
      const Disk2& a = disks_[i];
      add(a.z - a.R);
      add(a.z + a.R);
      for (const double x : {0.0, r_}) {
        const double q = a.R * a.R - (x - a.s) * (x - a.s);
        if (q >= 0.0) {
          add(a.z - std::sqrt(q));
          add(a.z + std::sqrt(q));
        }
      }
      for (std::size_t j = i + 1; j < disks_.size(); ++j) {
        const Disk2& b = disks_[j];
        const double dx = b.s - a.s, dy = b.z - a.z;
        const double D2 = dx * dx + dy * dy;
        const double D = std::sqrt(D2);
        if (D == 0.0 || D > a.R + b.R || D < std::abs(a.R - b.R)) continue;
        const double l = (a.R * a.R - b.R * b.R + D2) / (2.0 * D);
        const double hh = std::sqrt(std::max(0.0, a.R * a.R - l * l));
        const double mz = a.z + l * dy / D;
        add(mz + hh * dx / D);
        add(mz - hh * dx / D);
      }
    }
    std::sort(crit_.begin(), crit_.end());
    for (std::size_t i = 0; i < crit_.size(); ++i) {
      if (!rowCovered(crit_[i])) return false;
      if (i + 1 < crit_.size() && crit_[i + 1] > crit_[i] && !rowCovered(0.5 * (crit_[i] + crit_[i + 1]))) {
        return false;
      }
    }
    return true;
  }

  // ----- (C) axis chain only -----
  bool axisChain(std::vector<Ring>* out) const {
    const double k = std::sqrt(tau_ * (2.0 * r_ + tau_));
    if (k < r_ * 0.999999) return false;  // corner unreachable from the axis (r > (1+sqrt2) tau)
    const long n0 = std::max(1L, static_cast<long>(std::ceil(L_ / (2.0 * k))));
    for (long n = n0; n <= n0 + 8; ++n) {
      const double half = L_ / (2.0 * static_cast<double>(n));
      std::vector<Ring> c;
      bool ok = true;
      for (long i = 0; i < n && ok; ++i) {
        const double z = -H_ + half * static_cast<double>(2 * i + 1);
        const Ring g = makeRing(1, 0.0, z);
        const double rho = g.rho - mu_;
        ok = r_ * r_ + half * half <= rho * rho;
        c.push_back(g);
      }
      if (ok) {
        *out = std::move(c);
        return true;
      }
    }
    return false;
  }

  // ----- (A) rim ring pair + axis chain -----
  struct RimEval {
    double c1 = kInf;   // cap chord of the ring footprint reaches inward to radius c1
    double g1 = -kInf;  // side chord reaches from the cap down to distance g1
    bool ok = false;
  };

  // Rim ring (m, r - delta, H - e): corner check, cap and side reach (cap-relative).
  RimEval rim(int m, double delta, double e) const {
    RimEval ev;
    const Ring g = makeRing(m, r_ - delta, H_ - e);
    Disk2 d;
    if (g.a < 0.0 || depth(g.a, g.z) <= 0.0 || !footprint(g, &d)) return ev;
    const double R = d.R - 2.0 * mu_;
    const double dr = r_ - d.s;
    const double w0sq = R * R - e * e;
    const double wsq = R * R - dr * dr;
    if (!(w0sq > dr * dr)) return ev;  // the rim point (r, H) must be strictly inside
    ev.c1 = d.s - std::sqrt(w0sq);
    ev.g1 = e + std::sqrt(wsq);
    ev.ok = true;
    return ev;
  }

  // Largest admissible distance y1 of the first axis sphere (radius r + tau) from the cap.
  double firstBall(const RimEval& ev) const {
    const double rb = r_ + tau_ - 2.0 * mu_;
    const double k = std::sqrt(std::max(0.0, rb * rb - r_ * r_));
    double y = std::min(rb, ev.g1 + k);
    if (ev.c1 > 0.0) y = std::min(y, ev.c1 < rb ? std::sqrt(rb * rb - ev.c1 * ev.c1) : -kInf);
    return y;
  }

  bool longPlan(int m1, std::vector<Ring>* out) const {
    const double k = std::sqrt(tau_ * (2.0 * r_ + tau_));
    if (H_ < r_) return false;
    const double emax = std::min(H_, r_);
    double bestY = -kInf, bd = 0.0, be = 0.0;
    auto probe = [&](double delta, double e) {
      if (delta <= 0.0 || delta > r_ || e <= 0.0 || e > emax) return;
      const RimEval ev = rim(m1, delta, e);
      if (!ev.ok) return;
      const double y1 = firstBall(ev);
      if (y1 < r_) return;
      if (y1 > bestY) bestY = y1, bd = delta, be = e;
    };
    constexpr int kN = 24;
    for (int i = 1; i <= kN; ++i) {
      for (int j = 1; j <= kN; ++j) probe(r_ * i / kN, emax * j / kN);
    }
    if (bestY == -kInf) return false;
    double sd = r_ / kN, se = emax / kN;
    for (int round = 0; round < 3; ++round) {
      sd /= 4.0, se /= 4.0;
      const double cd = bd, ce = be;
      for (int i = -4; i <= 4; ++i) {
        for (int j = -4; j <= 4; ++j) probe(cd + i * sd, ce + j * se);
      }
    }
    // Axis spheres: y1 in [r, bestY]; one sphere at the centre if H fits there, else the
    // fewest equally spaced spheres with spacing <= 2k between the two end spheres.
    std::vector<Ring> c;
    c.push_back(makeRing(m1, r_ - bd, H_ - be));
    c.push_back(makeRing(m1, r_ - bd, -(H_ - be)));
    if (H_ <= bestY) {
      c.push_back(makeRing(1, 0.0, 0.0));
    } else {
      const double kk = k - 1e3 * mu_;  // overlap the slabs well beyond the certificate margin
      long gaps = std::max(1L, static_cast<long>(std::ceil((L_ - 2.0 * bestY) / (2.0 * kk))));
      const double need = std::max(r_, 0.5 * (L_ - 2.0 * kk * static_cast<double>(gaps)));
      const double y1 = 0.5 * (need + bestY);
      for (long i = 0; i <= gaps; ++i) {
        const double z = (H_ - y1) - (L_ - 2.0 * y1) * static_cast<double>(i) / static_cast<double>(gaps);
        c.push_back(makeRing(1, 0.0, z));
      }
    }
    *out = std::move(c);
    return true;
  }

  // Upper bound on useful rim ring sizes: a rim sphere covers an arc of the rim of length
  // at most 2 * rho <= 2 (tau + r); far more than pi r / tau spheres are never needed.
  int maxRimCount() const {
    return static_cast<int>(std::min(4096.0, 16.0 + 4.0 * std::ceil(r_ / tau_)));
  }

  // (A2) rim ring pair + inner cap ring pair + axis chain, for long cylinders where one rim
  // ring cannot reach the first axis sphere's cap chord (large r / tau). The first axis
  // sphere sits at depth exactly r (y1 = r, which maximises its cap chord); for each rim
  // ring on the Pareto front and each inner ring position, the smallest inner ring count m2
  // whose footprint spans the cap gap (and the side gap, if any) is taken, and the end zone
  // is certified exactly.
  bool longPlanTwoRings(std::size_t bestCount, std::vector<Ring>* out) const {
    if (H_ < r_) return false;
    const double k = std::sqrt(tau_ * (2.0 * r_ + tau_));
    const double y1 = r_;
    const double ballCap = k - 2.0 * mu_;     // ball's cap chord at y1 = r
    const double sideStart = y1 - k + 2.0 * mu_;  // ball covers the side from here on
    const Ring ball = makeRing(1, 0.0, H_ - y1);
    // Axis spheres for the whole cylinder given end zones [0, y1 + k].
    std::vector<Ring> axis;
    if (2.0 * y1 >= L_) {
      axis.push_back(makeRing(1, 0.0, 0.0));
    } else {
      const double kk = k - 1e3 * mu_;  // overlap the slabs well beyond the certificate margin
      const long gaps = std::max(1L, static_cast<long>(std::ceil((L_ - 2.0 * y1) / (2.0 * kk))));
      for (long i = 0; i <= gaps; ++i) {
        axis.push_back(makeRing(1, 0.0, (H_ - y1) - (L_ - 2.0 * y1) * static_cast<double>(i) / static_cast<double>(gaps)));
      }
    }
    const std::size_t nAxis = axis.size();
    std::size_t best = bestCount;
    bool found = false;
    int firstFound = 0;
    for (int m1 = 3; m1 <= maxRimCount(); ++m1) {
      if (2 * static_cast<std::size_t>(m1) + nAxis >= best) break;
      if (firstFound > 0 && m1 > firstFound + 4) break;
      if (found && firstFound == 0) firstFound = m1 - 1;
      std::vector<RimChoice> front = paretoRims(m1, false);
      if (front.empty()) continue;
      constexpr std::size_t kRims = 8;
      std::vector<RimChoice> rims;
      for (std::size_t i = 0; i < std::min(kRims, front.size()); ++i) {
        rims.push_back(front[front.size() == 1 ? 0 : i * (front.size() - 1) / (std::min(kRims, front.size()) - 1)]);
      }
      for (const RimChoice& rc : rims) {
        if (rc.c1 <= ballCap) continue;  // single ring suffices: handled by (A)
        constexpr int kG = 6;
        for (int ia = 0; ia < kG; ++ia) {
          const double a2 = ballCap + (rc.c1 - ballCap) * (ia + 0.5) / kG;
          for (int ie = 1; ie <= kG; ++ie) {
            const double e2 = std::min(r_ - a2, y1) * ie / kG;
            if (e2 <= 0.0) continue;
            // Smallest m2 whose footprint spans the gaps (the footprint grows with m2, so
            // bisect; the exact certificate below is what guarantees coverage).
            auto spans = [&](int m2) {
              const Ring g = makeRing(m2, a2, H_ - e2);
              Disk2 d;
              if (!footprint(g, &d)) return false;
              const double R = d.R - 2.0 * mu_;
              if (R <= e2) return false;
              const double w = std::sqrt(R * R - e2 * e2);
              if (d.s - w > ballCap || d.s + w < rc.c1) return false;
              if (rc.g1 < sideStart) {  // side gap [g1, y1 - k] must lie in the footprint
                const double ds = r_ - d.s;
                if (ds >= R) return false;
                const double ws = std::sqrt(R * R - ds * ds);
                if (e2 - ws > rc.g1 || e2 + ws < sideStart) return false;
              }
              return true;
            };
            int hi = maxRimCount();
            if (!spans(hi)) continue;
            int lo = 2;  // spans(lo) is false or irrelevant
            while (hi - lo > 1) {
              const int mid = (lo + hi) / 2;
              (spans(mid) ? hi : lo) = mid;
            }
            const int m2 = hi;
            const std::size_t count = 2 * static_cast<std::size_t>(m1 + m2) + nAxis;
            if (count >= best) continue;
            // Certify the end zone [0, y1 + k] exactly with the rim ring, inner ring and ball
            // (by symmetry this certifies the other end; the chain covers the middle).
            std::vector<Ring> zone = {makeRing(m1, r_ - rc.delta, H_ - rc.e), makeRing(m2, a2, H_ - e2), ball};
            if (!coveredBand(zone, H_ - std::min(y1 + k - 1e3 * mu_, H_), H_)) continue;
            std::vector<Ring> c = zone;
            c.pop_back();
            c.push_back(makeRing(m1, r_ - rc.delta, -(H_ - rc.e)));
            c.push_back(makeRing(m2, a2, -(H_ - e2)));
            c.insert(c.end(), axis.begin(), axis.end());
            best = count;
            *out = std::move(c);
            found = true;
          }
        }
      }
    }
    return found;
  }

  // ----- (B) short cylinders -----
  // Pareto-optimal rim rings (small cap reach c1, large side reach g1) for ring count m.
  struct RimChoice {
    double delta, e, c1, g1;
  };
  std::vector<RimChoice> paretoRims(int m, bool atCentre) const {
    std::vector<RimChoice> pts;
    constexpr int kN = 40;
    const int nj = atCentre ? 1 : kN;
    // rim() keeps a ring only with delta, e < (1 + sqrt 2) tau (coreCanComplete()), so the grid
    // stops there: the same points are kept, from a seventh of the evaluations on Baxter's arm.
    const double reach = (1.0 + std::numbers::sqrt2) * tau_ * (1.0 + 1e-6);
    for (int i = 1; i <= kN; ++i) {
      const double delta = r_ * i / kN;
      if (delta >= reach) break;
      for (int j = 1; j <= nj; ++j) {
        const double e = atCentre ? H_ : std::min(H_, r_) * j / kN;
        if (e >= reach) break;
        const RimEval ev = rim(m, delta, e);
        if (ev.ok) pts.push_back({delta, e, ev.c1, ev.g1});
      }
    }
    std::sort(pts.begin(), pts.end(), [](const RimChoice& x, const RimChoice& y) {
      return x.c1 < y.c1 || (x.c1 == y.c1 && x.g1 > y.g1);
    });
    std::vector<RimChoice> front;
    double bestG = -kInf;
    for (const RimChoice& p : pts) {
      if (p.g1 > bestG) {
        front.push_back(p);
        bestG = p.g1;
      }
    }
    return front;
  }

  // Cheap necessary condition before the exact test: a few meridian points that any
  // covering must contain (cap centre, the points just beyond the rim ring's cap and side
  // reach, the middle of the side and of the axis). A candidate passes when every point lies
  // in the footprint of one of its rings; the rim rings' share (probeMask() of them) is the
  // same for every core tried with them, so shortSearch() takes it once per rim.
  static constexpr int kProbes = 9;
  static constexpr unsigned kAllProbes = (1u << kProbes) - 1;
  struct Probes {
    double p[kProbes][2];
  };
  Probes probesOf(const RimChoice& rc) const {
    return Probes{{{0.0, H_},
                   {std::clamp(rc.c1, 0.0, r_), H_},
                   {r_, std::clamp(H_ - rc.g1, 0.0, H_)},
                   {r_, 0.0},
                   {0.0, 0.0},
                   {0.5 * r_, 0.0},
                   {0.5 * r_, H_},
                   {0.75 * r_, H_},
                   {r_, 0.5 * H_}}};
  }
  // Bit i set: probe i lies in the footprint of one of rings[0, n).
  unsigned probeMask(const Ring* rings, std::size_t n, const Probes& probes) const {
    unsigned mask = 0;
    for (std::size_t k = 0; k < n; ++k) {
      Disk2 d;
      if (!footprint(rings[k], &d)) continue;
      const double R = d.R - mu_;
      if (!(R > 0.0)) continue;
      for (int i = 0; i < kProbes; ++i) {
        const double ds = probes.p[i][0] - d.s, dz = std::abs(probes.p[i][1]) - std::abs(d.z);
        if (ds * ds + dz * dz <= R * R) mask |= 1u << i;
      }
    }
    return mask;
  }

  enum class Core { None, Axis1, Axis2, Mid, MidAxis };
  struct Combo {
    std::size_t count;
    int m1;
    bool centreRim;
    Core core;
    int m3;
  };
  static constexpr int kCoreGrid = 32;

  // The core rings of candidate q (of kCoreGrid for the cores with a free parameter t).
  std::size_t coreOf(const Combo& cb, int q, Ring core[2]) const {
    std::size_t n = 0;
    const double t = (q + 0.5) / kCoreGrid;
    switch (cb.core) {
      case Core::None:
        break;
      case Core::Axis1:
        core[n++] = makeRing(1, 0.0, 0.0);
        break;
      case Core::Axis2:
        core[n++] = makeRing(1, 0.0, H_ * t);
        core[n++] = makeRing(1, 0.0, -H_ * t);
        break;
      case Core::Mid:
        core[n++] = makeRing(cb.m3, r_ * t, 0.0);
        break;
      case Core::MidAxis:
        core[n++] = makeRing(cb.m3, r_ * t, 0.0);
        core[n++] = makeRing(1, 0.0, 0.0);
        break;
    }
    return n;
  }

  // Necessary condition for any candidate of combo `cb` to pass the exact certificate, from
  // bounds that hold for every rim ring paretoRims() can return; checked before those rims are
  // searched, which is most of the time of the (B) search on cylinders it cannot improve
  // (on Baxter's arm, two thirds of building its distance engine; issue 11).
  //
  // A rim ring (m, a = r - delta, z = H - e) is only kept when the rim corner (r, H) is
  // strictly inside its footprint (rim()): R^2 > e^2 + dr^2 with dr = r - a cos(pi/m) >= delta
  // and R <= rho = tau + min(delta, e). So max(delta, e)^2 < tau^2 + 2 tau min(delta, e),
  // i.e. delta, e < (1 + sqrt 2) tau. Then its footprint reaches the side s = r only down to
  // g1 = e + sqrt(R^2 - dr^2) <= e + sqrt(tau^2 + 2 tau delta) < 2 (1 + sqrt 2) tau from the
  // cap. A centre rim (e = H) needs R^2 > H^2 + delta^2, impossible once H >= (1 + sqrt 2) tau.
  // The side points with |z| below H minus that reach must then lie in the core's footprints
  // (the certificate covers the whole meridian rectangle, its side s = r included). And the
  // cap centre (0, H): a rim footprint holding both it and the corner has R^2 >= s^2 + e^2 and
  // R^2 > (r - s)^2 + e^2 (s its centre's radius), with R <= tau + e and, as above,
  // e < (1 + sqrt 2) tau; so s, r - s < (1 + sqrt 2) tau and r < 2 (1 + sqrt 2) tau. For a
  // thicker cylinder the core must hold the cap centres too. The core does not depend on the
  // rim, so this is decided for each core candidate without the rims. The bounds are widened
  // by 1e-6 relative (rounding); a combo is skipped only when no core candidate passes, and a
  // skipped combo has no candidate the certificate would accept.
  bool coreCanComplete(const Combo& cb) const {
    constexpr double kWiden = 1.0 + 1e-6;
    const double rimBound = (1.0 + std::numbers::sqrt2) * tau_ * kWiden;
    if (cb.centreRim) return H_ < rimBound;
    const double uncovered = H_ - 2.0 * rimBound;  // |z| < this: the core's share of the side
    const bool capCentres = r_ >= 2.0 * rimBound;  // the core's too
    if (uncovered <= 0.0 && !capCentres) return true;
    const int ncore = (cb.core == Core::None || cb.core == Core::Axis1) ? 1 : kCoreGrid;
    for (int q = 0; q < ncore; ++q) {
      Ring core[2];
      const std::size_t n = coreOf(cb, q, core);
      Disk2 disks[2];
      std::size_t k = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (footprint(core[i], &disks[k])) disks[k++].R *= kWiden;
      }
      if (capCentres) {
        bool top = false, bottom = false;
        for (std::size_t i = 0; i < k; ++i) {
          const Disk2& d = disks[i];
          top = top || d.s * d.s + (H_ - d.z) * (H_ - d.z) <= d.R * d.R;
          bottom = bottom || d.s * d.s + (H_ + d.z) * (H_ + d.z) <= d.R * d.R;
        }
        if (!top || !bottom) continue;
      }
      if (uncovered <= 0.0) return true;
      // The side intervals [lo, hi] of the core's footprints; does their union contain
      // [-uncovered, uncovered]?
      double lo[2], hi[2];
      std::size_t m = 0;
      for (std::size_t i = 0; i < k; ++i) {
        const double gap = r_ - disks[i].s;
        if (disks[i].R <= std::abs(gap)) continue;
        const double w = std::sqrt(disks[i].R * disks[i].R - gap * gap);
        lo[m] = disks[i].z - w, hi[m] = disks[i].z + w;
        ++m;
      }
      if (m == 2 && lo[1] < lo[0]) std::swap(lo[0], lo[1]), std::swap(hi[0], hi[1]);
      if (m >= 1 && lo[0] <= -uncovered) {
        double reach = hi[0];
        if (m == 2 && lo[1] <= reach) reach = std::max(reach, hi[1]);
        if (reach >= uncovered) return true;
      }
    }
    return false;
  }

  void shortSearch(std::vector<Ring>* best, std::size_t* bestCount) const {
    constexpr int kMaxM1 = 64;
    std::vector<Combo> combos;
    for (int m1 = 2; m1 <= kMaxM1; ++m1) {
      for (const bool centreRim : {false, true}) {
        const std::size_t rimCount = centreRim ? m1 : 2 * static_cast<std::size_t>(m1);
        if (rimCount >= *bestCount) continue;
        // Only combos cheaper than the best so far: the search below stops at the first
        // that is not, so the others would only be sorted.
        const auto add = [&](const Combo& cb) {
          if (cb.count < *bestCount) combos.push_back(cb);
        };
        add({rimCount, m1, centreRim, Core::None, 0});
        add({rimCount + 1, m1, centreRim, Core::Axis1, 0});
        add({rimCount + 2, m1, centreRim, Core::Axis2, 0});
        for (int m3 = 2; m3 <= 8; ++m3) {
          add({rimCount + m3, m1, centreRim, Core::Mid, m3});
          add({rimCount + m3 + 1, m1, centreRim, Core::MidAxis, m3});
        }
      }
    }
    std::stable_sort(combos.begin(), combos.end(),
                     [](const Combo& x, const Combo& y) { return x.count < y.count; });
    std::vector<std::vector<RimChoice>> rims[2];
    rims[0].resize(kMaxM1 + 1), rims[1].resize(kMaxM1 + 1);
    std::vector<bool> rimsDone[2] = {std::vector<bool>(kMaxM1 + 1, false),
                                     std::vector<bool>(kMaxM1 + 1, false)};
    long budget = 4000;  // bound on exact certificate evaluations (deterministic)
    std::vector<Ring> c;
    for (const Combo& cb : combos) {
      if (cb.count >= *bestCount || budget <= 0) break;
      if (!coreCanComplete(cb)) continue;
      const int side = cb.centreRim ? 1 : 0;
      if (!rimsDone[side][cb.m1]) {
        rims[side][cb.m1] = paretoRims(cb.m1, cb.centreRim);
        rimsDone[side][cb.m1] = true;
      }
      const auto& rimList = rims[side][cb.m1];
      const int ncore = (cb.core == Core::None || cb.core == Core::Axis1) ? 1 : kCoreGrid;
      for (const RimChoice& rc : rimList) {
        const Ring rims[2] = {makeRing(cb.m1, r_ - rc.delta, H_ - rc.e), makeRing(cb.m1, r_ - rc.delta, -(H_ - rc.e))};
        const std::size_t rimRings = cb.centreRim ? 1 : 2;
        const Probes probes = probesOf(rc);
        const unsigned rimMask = probeMask(rims, rimRings, probes);
        for (int q = 0; q < ncore && budget > 0; ++q) {
          Ring core[2];
          const std::size_t coreRings = coreOf(cb, q, core);
          if ((rimMask | probeMask(core, coreRings, probes)) != kAllProbes) continue;
          c.assign(rims, rims + rimRings);
          c.insert(c.end(), core, core + coreRings);
          --budget;
          if (covered(c)) {
            *best = c;
            *bestCount = cb.count;
            return;  // combos are sorted by count: the first certified one is the cheapest
          }
        }
      }
    }
  }

  // ----- (D) meridian grid fallback (always valid) -----
  std::vector<Ring> fallbackGrid() const {
    std::vector<Ring> a = fallbackGrid(std::min({tau_, r_, H_}));
    std::vector<Ring> b = fallbackGrid(std::min({1.5 * tau_, r_, H_}));
    return sphereCount(b) < sphereCount(a) ? b : a;
  }

  // Meridian grid with face depth e <= 1.5 tau: every meridian cell has half widths <= u =
  // 0.6 rho in s and z (outer cells: offset e <= 0.6 (tau + e)), so its half diagonal is
  // <= 0.85 rho < rho and a finite ring count m makes the footprint contain the cell.
  std::vector<Ring> fallbackGrid(double e) const {
    const double rho = tau_ + e;
    const double u = 0.6 * rho;
    std::vector<double> zs;
    double uz;
    if (H_ <= u) {
      zs.push_back(0.0);
      uz = H_;
    } else {
      const long n = 1 + std::max(1L, static_cast<long>(std::ceil((H_ - e) / u)));
      for (long i = 0; i < n; ++i) {
        zs.push_back(-(H_ - e) + 2.0 * (H_ - e) * static_cast<double>(i) / static_cast<double>(n - 1));
      }
      uz = std::max(e, (H_ - e) / static_cast<double>(n - 1));
    }
    const long K = r_ - e > 0.0 ? std::max(1L, static_cast<long>(std::ceil((r_ - e) / (2.0 * u)))) : 0;
    const double step = K > 0 ? (r_ - e) / static_cast<double>(K) : 0.0;
    std::vector<Ring> out;
    for (const double z : zs) {
      Ring axis;
      axis.m = 1;
      axis.z = z;
      axis.rho = rho;
      out.push_back(axis);
      for (long k = 1; k <= K; ++k) {
        const double a = step * static_cast<double>(k);
        const double left = a - 0.5 * step;
        const double right = k == K ? r_ : a + 0.5 * step;
        for (int m = 2;; ++m) {
          const double s0 = a * trigOf(m).cos;
          const double sn = a * trigOf(m).sin;
          const double dx = std::max(std::abs(s0 - left), std::abs(right - s0));
          if (dx * dx + uz * uz <= (rho * rho - sn * sn) * (1.0 - 1e-9)) {
            Ring g;
            g.m = m;
            g.a = a;
            g.z = z;
            g.rho = rho;
            out.push_back(g);
            break;
          }
        }
      }
    }
    return out;
  }

  double r_, H_, L_, tau_, mu_;
  mutable std::vector<Disk2> disks_;
  mutable std::vector<Trig> trig_;  // trigOf()'s, by ring size
  mutable std::vector<double> crit_;
  mutable std::vector<std::pair<double, double>> iv_;
};

std::vector<LocalSphere> coverCylinder(double r, double length, double tau) {
  CylinderCoverer coverer(r, length, tau);
  const std::vector<Ring> rings = coverer.solve();
  std::vector<LocalSphere> out;
  out.reserve(sphereCount(rings));
  for (const Ring& g : rings) {
    for (int k = 0; k < g.m; ++k) {
      const double phi = 2.0 * kPi * k / g.m;
      LocalSphere s;
      s.center = g.m == 1 ? Eigen::Vector3d(0.0, 0.0, g.z)
                          : Eigen::Vector3d(g.a * std::cos(phi), g.a * std::sin(phi), g.z);
      s.radius = g.rho;
      out.push_back(s);
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Convex polytope P (issue 12: URDF collision meshes), given by its face planes n.x <= h
// (ConvexPolytope: n unit, outward), its vertices and its triangles.
//
// Family: one sphere per cell of an adaptive binary partition of P's bounding box (each cell
// a box, split in two across its longest side until its part of P is certified; cells that
// miss P are dropped). A cell C gets the sphere B(p, rho) with rho = tau - sd(p), sd the
// exact signed distance to P (ConvexPolytope::signedDistance), for a centre p chosen below.
// PROTRUSION: for p inside, sd(p) = -depth and rho = tau + depth (protrusion lemma); for p
// outside, every point of the ball is within sd(p) + rho = tau of P. So (2) holds for every
// centre, by construction, and the construction only has to certify (1).
// COVERAGE certificate: C n P is a convex polytope, the hull of its vertices, so the ball
// holds it iff it holds those vertices. A vertex of C n P is the meeting of three face
// planes of C or of P: three of P (a vertex of P inside C), three of C (a corner of C inside
// P), or two of one and one of the other, i.e. on an edge of one solid and on the boundary
// of the other. Each is therefore an end point of an edge of C clipped to P or of an edge of
// P clipped to C (the vertices of either solid inside the other are end points of their own
// edges), and every such end point lies in C n P. The set S of those end points thus has
// C n P as its hull, and the cell is certified when max over S of |v - p| <= rho. The clipping
// widens both solids by 1e-12 of P's diameter and the test keeps a margin of 1e-9 of it: a
// widened clip only lengthens the clipped segments (S's hull grows, which is conservative),
// and the margin absorbs the rounding of the clip points and of the distances.
// Centre: f(p) = max_S |v - p| + sd(p) is convex (a maximum of norms plus a convex
// function), and the cell is certified when f(p) <= tau (less the margin). The search
// starts at the mean of S (in C n P up to the widening) and walks a compass pattern (the
// axes, the direction of the farthest point of S and the inward normal of the nearest
// face), halving its step when no direction improves. Every cell with a diameter up to
// tau - margin is certified at its start, so the partition is finite: near P's surface cells
// stay large where P is flat (a ball centred at depth d holds a cap of the face of radius
// sqrt(2 d tau + tau^2)), and small only near edges and corners.
// Finally a sphere contained in another one is dropped (the union, hence (1) and (2), stays).
// ---------------------------------------------------------------------------------------
class ConvexCoverer {
 public:
  ConvexCoverer(const ConvexPolytope& polytope, double tau)
      : p_(polytope), tau_(tau), scale_((polytope.upper() - polytope.lower()).norm()),
        widen_(1e-12 * scale_), margin_(1e-9 * scale_) {
    // P's edges, once each (the triangles of one facet add their diagonals: harmless, their
    // clipped end points lie in P too).
    std::vector<std::pair<int, int>> edges;
    for (const auto& t : p_.triangles()) {
      for (int k = 0; k < 3; ++k) edges.emplace_back(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]));
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    edges_ = std::move(edges);
  }

  std::vector<LocalSphere> solve() {
    Cell root;
    root.lo = p_.lower().array() - widen_;
    root.hi = p_.upper().array() + widen_;
    for (std::size_t k = 0; k < p_.planeNormals().size(); ++k) root.planes.push_back(static_cast<int>(k));
    for (std::size_t e = 0; e < edges_.size(); ++e) root.edges.push_back(static_cast<int>(e));
    visit(root, 0);
    return pruned();
  }

 private:
  struct Cell {
    Eigen::Vector3d lo, hi;
    std::vector<int> planes;  // P's face planes that cut the cell (the others hold it whole)
    std::vector<int> edges;   // P's edges that meet the (widened) cell
  };

  // Clips the segment a + t (b - a), t in [t0, t1], to the half space n.x <= h; false if
  // nothing is left.
  static bool clipToHalfSpace(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& n, double h,
                              double* t0, double* t1) {
    const double fa = n.dot(a) - h, fb = n.dot(b) - h;
    if (fa <= 0.0 && fb <= 0.0) return true;  // wholly inside
    if (fa > 0.0 && fb > 0.0) return false;   // wholly outside
    const double t = fa / (fa - fb);          // the crossing, fa and fb of opposite signs
    if (fa > 0.0) {
      *t0 = std::max(*t0, t);
    } else {
      *t1 = std::min(*t1, t);
    }
    return *t0 <= *t1;
  }

  // The signed distance and f(p) for the end points S.
  double f(const Eigen::Vector3d& q, double* sd) const {
    double reach = 0.0;
    for (const Eigen::Vector3d& v : s_) reach = std::max(reach, (v - q).squaredNorm());
    *sd = p_.signedDistance(q);
    return std::sqrt(reach) + *sd;
  }

  void visit(Cell& cell, int level) {
    if (level > 200) throw std::logic_error("coverWithSpheres: the convex partition does not end");
    const Eigen::Vector3d mid = 0.5 * (cell.lo + cell.hi), half = 0.5 * (cell.hi - cell.lo);
    const auto& normals = p_.planeNormals();
    const auto& offsets = p_.planeOffsets();
    // Planes: a cell wholly outside one is dropped; one that holds the cell whole cuts none of
    // its sub-cells either.
    std::vector<int> planes;
    for (const int k : cell.planes) {
      const Eigen::Vector3d& n = normals[static_cast<std::size_t>(k)];
      const double centre = n.dot(mid) - offsets[static_cast<std::size_t>(k)];
      const double spread = n.cwiseAbs().dot(half);
      if (centre - spread > widen_) return;  // the whole cell is outside this face: misses P
      if (centre + spread > 0.0) planes.push_back(k);
    }
    cell.planes = std::move(planes);
    s_.clear();
    // P's edges clipped to the cell (its six faces as half spaces, widened).
    std::vector<int> edges;
    const auto& vertices = p_.vertices();
    for (const int e : cell.edges) {
      const Eigen::Vector3d& a = vertices[static_cast<std::size_t>(edges_[static_cast<std::size_t>(e)].first)];
      const Eigen::Vector3d& b = vertices[static_cast<std::size_t>(edges_[static_cast<std::size_t>(e)].second)];
      double t0 = 0.0, t1 = 1.0;
      bool kept = true;
      for (int axis = 0; axis < 3 && kept; ++axis) {
        const Eigen::Vector3d u = Eigen::Vector3d::Unit(axis);
        kept = clipToHalfSpace(a, b, u, cell.hi[axis] + widen_, &t0, &t1) &&
               clipToHalfSpace(a, b, -u, -(cell.lo[axis] - widen_), &t0, &t1);
      }
      if (!kept) continue;
      edges.push_back(e);
      s_.push_back(a + t0 * (b - a));
      s_.push_back(a + t1 * (b - a));
    }
    cell.edges = std::move(edges);
    // The cell's twelve edges clipped to P (only the planes that cut it, widened).
    for (int axis = 0; axis < 3; ++axis) {
      const int i = (axis + 1) % 3, j = (axis + 2) % 3;
      for (int corner = 0; corner < 4; ++corner) {
        Eigen::Vector3d a = cell.lo, b;
        a[i] = corner & 1 ? cell.hi[i] : cell.lo[i];
        a[j] = corner & 2 ? cell.hi[j] : cell.lo[j];
        b = a;
        b[axis] = cell.hi[axis];
        double t0 = 0.0, t1 = 1.0;
        bool kept = true;
        for (std::size_t m = 0; m < cell.planes.size() && kept; ++m) {
          const auto k = static_cast<std::size_t>(cell.planes[m]);
          kept = clipToHalfSpace(a, b, normals[k], offsets[k] + widen_, &t0, &t1);
        }
        if (!kept) continue;
        s_.push_back(a + t0 * (b - a));
        s_.push_back(a + t1 * (b - a));
      }
    }
    if (s_.empty()) return;  // C n P has no vertex: it is empty
    if (certify(half.norm())) return;
    // Split across the longest side.
    int axis = 0;
    for (int k = 1; k < 3; ++k) {
      if (half[k] > half[axis]) axis = k;
    }
    Cell lower = cell, upper = std::move(cell);
    lower.hi[axis] = upper.lo[axis] = mid[axis];
    visit(lower, level + 1);
    visit(upper, level + 1);
  }

  // Searches a centre for the cell whose end points are in s_; emits its sphere if certified.
  bool certify(double half_diagonal) {
    const double target = tau_ - margin_;
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& v : s_) q += v;
    q /= static_cast<double>(s_.size());
    double sd = 0.0;
    double best = f(q, &sd);
    // Far from certifiable (a deep cell much larger than tau): no search, split at once.
    if (best > target + half_diagonal) return false;
    double step = 0.25 * half_diagonal;
    for (int iteration = 0; iteration < 40 && best > target && step > 1e-3 * tau_; ++iteration) {
      Eigen::Vector3d dirs[8];
      for (int k = 0; k < 3; ++k) dirs[2 * k] = Eigen::Vector3d::Unit(k), dirs[2 * k + 1] = -Eigen::Vector3d::Unit(k);
      Eigen::Vector3d far = q;
      for (const Eigen::Vector3d& v : s_) {
        if ((v - q).squaredNorm() > (far - q).squaredNorm()) far = v;
      }
      dirs[6] = (far - q).norm() > 0.0 ? Eigen::Vector3d((far - q).normalized()) : Eigen::Vector3d::UnitX();
      std::size_t nearest = 0;
      double nearest_value = -kInf;
      for (std::size_t k = 0; k < p_.planeNormals().size(); ++k) {
        const double v = p_.planeNormals()[k].dot(q) - p_.planeOffsets()[k];
        if (v > nearest_value) nearest_value = v, nearest = k;
      }
      dirs[7] = -p_.planeNormals()[nearest];
      Eigen::Vector3d next = q;
      double next_value = best, next_sd = sd;
      for (const Eigen::Vector3d& d : dirs) {
        double trial_sd = 0.0;
        const Eigen::Vector3d trial = q + step * d;
        const double value = f(trial, &trial_sd);
        if (value < next_value) next = trial, next_value = value, next_sd = trial_sd;
      }
      if (next_value < best) {
        q = next, best = next_value, sd = next_sd;
      } else {
        step *= 0.5;
      }
    }
    if (!(best <= target)) return false;
    LocalSphere s;
    s.center = q;
    s.radius = tau_ - sd;  // >= max_S |v - q| + margin > 0
    out_.push_back(s);
    return true;
  }

  // Drops every sphere that lies inside another (the first of two equal ones stays).
  std::vector<LocalSphere> pruned() const {
    std::vector<LocalSphere> kept;
    for (std::size_t i = 0; i < out_.size(); ++i) {
      bool inside = false;
      for (std::size_t j = 0; j < out_.size() && !inside; ++j) {
        if (j == i) continue;
        const double gap = (out_[i].center - out_[j].center).norm() + out_[i].radius;
        inside = gap < out_[j].radius || (gap <= out_[j].radius && j < i);
      }
      if (!inside) kept.push_back(out_[i]);
    }
    return kept;
  }

  const ConvexPolytope& p_;
  double tau_, scale_, widen_, margin_;
  std::vector<std::pair<int, int>> edges_;
  std::vector<Eigen::Vector3d> s_;  // the current cell's end points
  std::vector<LocalSphere> out_;
};

std::vector<LocalSphere> coverConvex(const ConvexPolytope& polytope, double tau) {
  return ConvexCoverer(polytope, tau).solve();
}

// A shape and tolerance, compared exactly (coverWithSpheres()'s memo).
using CoverKey = std::tuple<int, double, double, double, double, double, double>;

}  // namespace

// The memos below are bounded by the spheres they hold (each 32 bytes): every new tolerance
// or size is a new entry, a fine tolerance covers a link with thousands of spheres, and a
// process that loads many scenarios (a fuzzer's hundreds of thousands) grew without end. A
// full memo is emptied and refilled; Baxter at the 1 cm default needs a few thousand spheres.
constexpr std::size_t kMaxRememberedSpheres = std::size_t{1} << 18;  // 8 MiB of spheres per memo

std::vector<LocalSphere> coverWithSpheres(const Shape& shape, double tolerance) {
  if (!(std::isfinite(tolerance) && tolerance > 0.0)) {
    throw std::invalid_argument("coverWithSpheres: tolerance must be positive and finite, got " +
                                numberText(tolerance));
  }
  if (shape.type == ShapeType::Convex) {
    if (!shape.polytope) throw std::invalid_argument("coverWithSpheres: a convex shape needs its polytope");
    // Memoized like the primitives below, by the polytope's identity: polytopes are immutable
    // and shared by every Shape made from one mesh, and the memo keeps each one alive, so its
    // address cannot be reused by another polytope while the entry exists.
    using ConvexKey = std::pair<const ConvexPolytope*, double>;
    struct ConvexCover {
      std::shared_ptr<const ConvexPolytope> polytope;
      std::vector<LocalSphere> spheres;
    };
    static std::mutex convex_mutex;
    static std::map<ConvexKey, ConvexCover> convex_covers;
    static std::size_t convex_spheres = 0;  // held by convex_covers
    const ConvexKey key{shape.polytope.get(), tolerance};
    {
      const std::lock_guard lock(convex_mutex);
      if (const auto it = convex_covers.find(key); it != convex_covers.end()) return it->second.spheres;
    }
    std::vector<LocalSphere> out = coverConvex(*shape.polytope, tolerance);
    const std::lock_guard lock(convex_mutex);
    if (convex_spheres + out.size() > kMaxRememberedSpheres) {
      convex_covers.clear();
      convex_spheres = 0;
    }
    if (convex_covers.emplace(key, ConvexCover{shape.polytope, out}).second) convex_spheres += out.size();
    return out;
  }
  const bool sizesOk = shape.type == ShapeType::Box
                           ? (shape.size.array() > 0.0).all() && shape.size.allFinite()
                           : std::isfinite(shape.radius) && shape.radius > 0.0 &&
                                 (shape.type == ShapeType::Sphere ||
                                  (std::isfinite(shape.length) && shape.length > 0.0));
  if (!sizesOk) throw std::invalid_argument("coverWithSpheres: shape sizes must be positive and finite");
  if (shape.type == ShapeType::Sphere) {
    LocalSphere s;
    s.radius = shape.radius;
    return {s};
  }
  // The searches take up to a millisecond per cylinder, and a process asks for the same
  // covers again and again: a robot has several links of one size (Baxter's arms are
  // mirror images, two of a wrist's cylinders are alike), and every distance engine of the
  // process (the scenario's, each batch run's, each test's) covers the same links. So each
  // cover is computed once per process and kept, by its exact shape and tolerance.
  const CoverKey key{static_cast<int>(shape.type), shape.size.x(), shape.size.y(), shape.size.z(),
                     shape.radius,                 shape.length,   tolerance};
  static std::mutex mutex;
  static std::map<CoverKey, std::vector<LocalSphere>> covers;
  static std::size_t remembered_spheres = 0;  // held by covers
  {
    const std::lock_guard lock(mutex);
    if (const auto it = covers.find(key); it != covers.end()) return it->second;
  }
  std::vector<LocalSphere> out;
  switch (shape.type) {
    case ShapeType::Capsule: out = coverCapsule(shape.radius, shape.length, tolerance); break;
    case ShapeType::Box: out = coverBox(shape.size, tolerance); break;
    case ShapeType::Cylinder: out = coverCylinder(shape.radius, shape.length, tolerance); break;
    case ShapeType::Convex: break;  // above
    default: throw std::invalid_argument("coverWithSpheres: unknown shape type");
  }
  const std::lock_guard lock(mutex);
  if (remembered_spheres + out.size() > kMaxRememberedSpheres) {
    covers.clear();
    remembered_spheres = 0;
  }
  if (covers.emplace(key, out).second) remembered_spheres += out.size();
  return out;
}

}  // namespace safeplan
