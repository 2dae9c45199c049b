#pragma once
// Self pairs that only one or two joints move apart, tabulated (issue 15; internal header of
// the collision layer).
//
// Some self pairs are near in most states: a Baxter arm's lower shoulder against the torso
// (every state), the elbow's cover against the torso (two in three), against the upper
// shoulder and against the forearm's cover (one in three). The first screen does not settle
// them, and each cost a sphere-tree descent per state, 0.1-0.4 us. Yet their distance depends
// on two joints at most: the joints below the two links' common
// ancestor (a joint above both moves them rigidly together). Over the box of those joints'
// limits, cut into cells, a table holds per cell a lower bound on the pair's sphere-model
// distance anywhere in the cell: the bound at the cell's centre, less Eq. 10's travel
// (Appendix A) from the centre to the cell's farthest corner, sum_j R_j w_j / 2. A state then
// costs the pair one lookup, and only where the lookup is not positive does the descent run.
//
// Because the travel bounds how far any sphere of either link moves, the tabulated bound is
// at most the sphere model's own distance everywhere in the cell: what the screen proves free
// with it, the sphere model proves free too, and every contact verdict is still FCL's.
#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <functional>
#include <limits>
#include <vector>

namespace safeplan::internal {

/// One self pair's table over joints joint[0] and joint[1] of the group (the same joint twice
/// for a pair that one joint moves): cells[k] cells of width (upper[k] - lower[k]) / cells[k]
/// along joint k's limits, row-major, each value a lower bound rounded down to float.
struct PairTable {
  std::uint32_t joint[2] = {0, 0};
  double lower[2] = {0.0, 0.0};
  double cells_per_radian[2] = {0.0, 0.0};  // 0 for the second axis of a one-joint table
  std::uint32_t cells[2] = {1, 1};
  std::vector<float> bound;

  /// The bound at configuration q (group joint order); -inf where q is outside the table's
  /// range (beyond the joint limits, or not a number). No allocation.
  double at(const double* q) const {
    const double u = (q[joint[0]] - lower[0]) * cells_per_radian[0];
    const double v = (q[joint[1]] - lower[1]) * cells_per_radian[1];
    // A state at an upper limit lies in the last cell, which is closed there.
    if (!(u >= 0.0 && u <= cells[0] && v >= 0.0 && v <= cells[1])) return -std::numeric_limits<double>::infinity();
    const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(u), cells[0] - 1);
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(v), cells[1] - 1);
    return bound[i * cells[1] + k];
  }

  /// True when every cell that the straight joint-space segment qa -> qb passes through (its
  /// projection on the table's joints) bounds the pair above 0: the pair is then apart
  /// everywhere on the segment, as its distance depends on these joints alone. False (no
  /// proof) where an end is outside the table. No allocation.
  bool provesApart(const double* qa, const double* qb) const;
};

/// What makePairTable() needs to know of one of the pair's joints: its group index, its
/// limits (finite, lower < upper) and the pair's Eq. 10 coefficient R_j [m/rad] for it.
struct TabulatedJoint {
  std::uint32_t index = 0;
  double lower = 0.0, upper = 0.0;
  double coefficient = 0.0;
};

/// The table of a pair over one or two joints, with cells narrow enough that each joint's
/// share of the travel is at most `travel_per_joint` [m] (at most `max_cells` cells in all:
/// wider where that would need more). `bound_at(q0, q1, need)` is a lower bound on the pair's
/// sphere-model distance with the joints at (q0, q1) (q1 unused for one joint), refined as far
/// as `need` [m] (above it, any bound above it will do); asked with need = the travel it is
/// to cover + `need_beyond_travel`.
PairTable makePairTable(const std::vector<TabulatedJoint>& joints, double travel_per_joint, std::size_t max_cells,
                        double need_beyond_travel, const std::function<double(double, double, double)>& bound_at);

}  // namespace safeplan::internal
