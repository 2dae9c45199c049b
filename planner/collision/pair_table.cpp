#include "pair_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace safeplan::internal {

namespace {
// The float at or below x (a bound stays a bound when rounded down).
float roundedDown(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
}  // namespace

bool PairTable::provesApart(const double* qa, const double* qb) const {
  if (!(at(qa) > 0.0) || !(at(qb) > 0.0)) return false;  // outside, or not apart at an end
  // In cell units: u along joint 0, v along joint 1 (0 for a one-joint table).
  const double ua = (qa[joint[0]] - lower[0]) * cells_per_radian[0], ub = (qb[joint[0]] - lower[0]) * cells_per_radian[0];
  const double va = (qa[joint[1]] - lower[1]) * cells_per_radian[1], vb = (qb[joint[1]] - lower[1]) * cells_per_radian[1];
  // Pieces at most a cell long along either joint, each covered by the box of cells round
  // its ends (a line's extremes are at its ends), widened by a little against rounding: every
  // cell the segment touches is looked at, some next to it as well.
  const double du = ub - ua, dv = vb - va;
  const auto pieces = static_cast<std::size_t>(std::ceil(std::max({std::abs(du), std::abs(dv), 1.0})));
  constexpr double kWiden = 1e-9;  // [cells]
  auto cell = [](double x, std::uint32_t n) {
    return static_cast<std::size_t>(std::clamp(std::floor(x), 0.0, static_cast<double>(n - 1)));
  };
  for (std::size_t p = 0; p < pieces; ++p) {
    const double t0 = static_cast<double>(p) / static_cast<double>(pieces);
    const double t1 = static_cast<double>(p + 1) / static_cast<double>(pieces);
    const double u0 = ua + t0 * du, u1 = p + 1 == pieces ? ub : ua + t1 * du;
    const double v0 = va + t0 * dv, v1 = p + 1 == pieces ? vb : va + t1 * dv;
    const std::size_t i_lo = cell(std::min(u0, u1) - kWiden, cells[0]), i_hi = cell(std::max(u0, u1) + kWiden, cells[0]);
    const std::size_t k_lo = cell(std::min(v0, v1) - kWiden, cells[1]), k_hi = cell(std::max(v0, v1) + kWiden, cells[1]);
    for (std::size_t i = i_lo; i <= i_hi; ++i) {
      for (std::size_t k = k_lo; k <= k_hi; ++k) {
        if (!(bound[i * cells[1] + k] > 0.0f)) return false;
      }
    }
  }
  return true;
}

PairTable makePairTable(const std::vector<TabulatedJoint>& joints, double travel_per_joint, std::size_t max_cells,
                        double need_beyond_travel, const std::function<double(double, double, double)>& bound_at) {
  if (joints.empty() || joints.size() > 2) throw std::invalid_argument("makePairTable: one or two joints");
  if (!(travel_per_joint > 0.0) || max_cells == 0) throw std::invalid_argument("makePairTable: no cells");
  if (!(need_beyond_travel >= 0.0)) throw std::invalid_argument("makePairTable: a negative need");
  for (const TabulatedJoint& j : joints) {
    if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || !(j.lower < j.upper) || !(j.coefficient >= 0.0)) {
      throw std::invalid_argument("makePairTable: a joint without finite limits");
    }
  }
  PairTable t;
  // Cells of width w give the joint a travel of R w / 2 at most: w = 2 travel / R.
  std::size_t n[2] = {1, 1};
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const double span = joints[k].upper - joints[k].lower;
    const double want = joints[k].coefficient * span / (2.0 * travel_per_joint);
    n[k] = static_cast<std::size_t>(std::clamp(std::ceil(want), 1.0, static_cast<double>(max_cells)));
  }
  // Over the budget: both axes coarser by the same factor.
  while (n[0] * n[1] > max_cells) {
    for (std::size_t& c : n) c = std::max<std::size_t>(1, c * 9 / 10);
  }
  const TabulatedJoint& second = joints.back();
  double width[2] = {0.0, 0.0}, travel = 0.0;
  for (std::size_t k = 0; k < 2; ++k) {
    const TabulatedJoint& j = k < joints.size() ? joints[k] : second;
    t.joint[k] = j.index;
    t.cells[k] = static_cast<std::uint32_t>(n[k]);
    if (k < joints.size()) {
      width[k] = (j.upper - j.lower) / static_cast<double>(n[k]);
      t.lower[k] = j.lower;
      t.cells_per_radian[k] = static_cast<double>(n[k]) / (j.upper - j.lower);
      travel += j.coefficient * 0.5 * width[k];
    }
  }
  // Blocks of kBlock x kBlock cells first: where a block's centre, less the travel to the
  // block's corners, already bounds the pair above 0, every cell of the block takes that bound
  // (a pair kept apart by centimetres over the whole block needs no finer look); only the
  // other blocks are evaluated cell by cell: on Baxter a third of the cells of the torso's
  // pairs, all of those of the forearm's cover against the elbow's (never that far apart).
  constexpr std::size_t kBlock = 4;
  t.bound.resize(n[0] * n[1]);
  const std::size_t blocks1 = joints.size() > 1 ? (n[1] + kBlock - 1) / kBlock : 1;
  const std::size_t step1 = joints.size() > 1 ? kBlock : 1;
  for (std::size_t bi = 0; bi < n[0]; bi += kBlock) {
    const std::size_t ei = std::min(n[0], bi + kBlock);
    for (std::size_t bk_index = 0; bk_index < blocks1; ++bk_index) {
      const std::size_t bk = bk_index * step1, ek = std::min(n[1], bk + step1);
      // The block's centre and its travel, from its cells' extent.
      const double span0 = static_cast<double>(ei - bi) * width[0], span1 = static_cast<double>(ek - bk) * width[1];
      const double q0 = joints[0].lower + static_cast<double>(bi) * width[0] + 0.5 * span0;
      const double q1 = joints.size() > 1 ? joints[1].lower + static_cast<double>(bk) * width[1] + 0.5 * span1 : 0.0;
      double block_travel = joints[0].coefficient * 0.5 * span0;
      if (joints.size() > 1) block_travel += joints[1].coefficient * 0.5 * span1;
      const double block = bound_at(q0, q1, block_travel + need_beyond_travel) - block_travel;
      const bool settled = block > 0.0 && (ei - bi) * (ek - bk) > 1;
      for (std::size_t i = bi; i < ei; ++i) {
        for (std::size_t k = bk; k < ek; ++k) {
          double value = block;
          if (!settled) {
            const double c0 = joints[0].lower + (static_cast<double>(i) + 0.5) * width[0];
            const double c1 = joints.size() > 1 ? joints[1].lower + (static_cast<double>(k) + 0.5) * width[1] : 0.0;
            value = bound_at(c0, c1, travel + need_beyond_travel) - travel;
          }
          t.bound[i * n[1] + k] = roundedDown(value);
        }
      }
    }
  }
  return t;
}

}  // namespace safeplan::internal
