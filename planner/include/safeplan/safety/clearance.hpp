#pragma once
// Clearance of a straight joint-space segment (paper §4.2, Appendix A, Algorithms 1 and 4):
// bisection continuous collision checking with per-link motion bounds, the priority queue
// ordered by Algorithm 1 (weighted estimates when both segments are free, raw otherwise),
// refined until the most dangerous entry's motion bound is at most epsilon. The motion bound
// of a sub-segment is Eq. 10 sharpened by the segment's ends (SegmentTravel,
// motion_bound.hpp), never above Eq. 10's own: Eq. 11 and 12 hold as written with it.
#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "safeplan/collision/distance_engine.hpp"

namespace safeplan {

/// [m] The finest clearance accuracy accepted: Algorithm 4's work near a contact grows as
/// 1 / epsilon (issue 13, item 11).
inline constexpr double kSmallestEpsilon = 1e-4;

struct ClearanceOptions {
  double epsilon = 0.01;                        ///< [m] stop when the top's lambda <= epsilon
  DistanceModel model = DistanceModel::Spheres;  ///< distance model of the estimates
  /// Rank the pairs by enclosing-sphere lower bounds of their end distances and evaluate a
  /// pair's real distances only when it reaches the top of the queue (same result, far fewer
  /// evaluations). Off: every pair is evaluated at both ends first, as Algorithm 4 reads.
  bool rank_pairs_by_bounds = true;
};

struct ClearanceResult {
  /// A contact of the distance model on the segment, or no proof of freedom once the motion
  /// bound is below 1e-6 m. Not an estimate <= 0: a segment whose estimate is <= 0 is
  /// bisected on until it is proven free (then clearance 0) or a contact is found.
  bool collision = false;
  /// Estimated clearance delta of the most dangerous pair (Eq. 11) [m]; +inf without
  /// obstacles. Eq. 12: delta_exact - epsilon/2 <= delta <= delta_exact, delta_exact being
  /// the minimum of the same distance model over the segment (weighted, for the pair chosen).
  double clearance = 0.0;
  double weighted_clearance = 0.0;  ///< delta * wf, the value the cost uses (Eq. 4)
  double weight = 1.0;              ///< wf of the obstacle of that pair
  LinkSlot link_slot;               ///< of the pair; not valid() without one
  int obstacle = -1;
  /// Pair distance evaluations (of the chosen model), end states included; the cheap
  /// enclosing-sphere bounds that rank the pairs first are not counted.
  std::size_t evaluations = 0;
};

class ClearanceWorkspace;

class SegmentClearance {
 public:
  /// `engine` must outlive this. Throws std::invalid_argument unless epsilon > 0.
  SegmentClearance(const DistanceEngine& engine, ClearanceOptions options = {});

  std::unique_ptr<ClearanceWorkspace> makeWorkspace() const;

  /// Algorithm 4 from qa to qb (group order). No allocation once the workspace has been
  /// used on a segment as large.
  ClearanceResult evaluate(const double* qa, const double* qb, ClearanceWorkspace& ws) const;

  /// Validity only: true when Eq. 10 proves every (link, obstacle) pair free on the whole
  /// segment, bisecting only until the proof holds (no epsilon: a segment whose clearance is
  /// below epsilon is still free if it is). False at a contact of the distance model, or when
  /// a sub-segment's motion bound falls below 1e-6 m without a proof (conservative).
  bool obstacleFree(const double* qa, const double* qb, ClearanceWorkspace& ws) const;
  /// The same bisection guarding the checked self-collision pairs, for validity only (no
  /// clearance): true when the segment is proven free of self-contact (Eq. 10 holds on
  /// every sub-segment), false at a contact or when a sub-segment's motion bound falls below
  /// 1e-6 m without a proof (then the links are closer than a micrometre: conservative).
  bool selfCollisionFree(const double* qa, const double* qb, ClearanceWorkspace& ws) const;

  const ClearanceOptions& options() const { return options_; }
  const DistanceEngine& engine() const { return engine_; }

 private:
  enum class Stop { AtEpsilon, AtProof };
  ClearanceResult bisect(const double* qa, const double* qb, ClearanceWorkspace& ws, Stop stop) const;
  const DistanceEngine& engine_;
  ClearanceOptions options_;
};

/// Per-thread scratch space of SegmentClearance.
class ClearanceWorkspace {
 public:
  explicit ClearanceWorkspace(const DistanceEngine& engine);
  ~ClearanceWorkspace();

  struct Data;
  Data& data() { return *data_; }

 private:
  std::unique_ptr<Data> data_;
};

}  // namespace safeplan
