#pragma once
// The bi-objective cost of states, segments and paths (paper §4.4): the clearance
// objective (weighted, with body-part priorities) and the awareness objective combined into
// Cost values (cost.hpp), state by state (Eq. 3), segment by segment (Eq. 4) and along a
// path (Eq. 7).
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "safeplan/safety/awareness.hpp"
#include "safeplan/safety/clearance.hpp"
#include "safeplan/safety/cost.hpp"

namespace safeplan {

/// One segment's verdict: its cost, or the reason it is not allowed.
struct SegmentCost {
  bool valid = false;          ///< free of obstacle and self-collision
  bool self_collision = false; ///< invalid because of a self-contact
  Cost cost;                   ///< Eq. 4; meaningful when valid
  ClearanceResult clearance;   ///< the most dangerous pair along the segment
};

struct PathCost {
  bool valid = false;                 ///< every segment valid
  int first_invalid_segment = -1;     ///< index into segments, -1 when valid
  std::vector<Cost> states;           ///< Eq. 3 at each waypoint
  std::vector<SegmentCost> segments;  ///< Eq. 4 for each segment
  Cost total = Cost::identity();      ///< Eq. 7: the segments folded from the first waypoint
};

/// Eq. 7 folded from the other end: the path's segments (valid ones, as `total` folds
/// them) from the last waypoint back to the first, i.e. the cost of the reversed path seen
/// from the goal. A segment's cost does not depend on its direction (§4.4), so layer 1 is
/// `total`'s (Eq. 6 is commutative); layer 2 (§5.1.5) depends on the order of the segments
/// and can differ: it tells whether the path escapes from a poor goal as it does from a poor
/// start. identity() for a path without segments.
Cost costFromGoal(const PathCost& cost);

class CostWorkspace;

class CostEvaluator {
 public:
  /// Both must outlive this, and share the robot model and group.
  CostEvaluator(const SegmentClearance& clearance, const SegmentAwareness& awareness);

  std::unique_ptr<CostWorkspace> makeWorkspace() const;

  /// Eq. 3 for the state q on its own: the smallest wf * distance over the pairs, and the
  /// worst deviation. (Along a tree, Cost(q) is the path cost, pathCost().)
  Cost stateCost(const double* q, CostWorkspace& ws) const;
  /// The first row of Eq. 3 alone: the smallest wf * distance over the pairs [m].
  double stateClearance(const double* q, CostWorkspace& ws) const;
  /// True when q is within the joint limits, no link touches an obstacle (distance > 0 in
  /// the clearance's distance model) and no checked self pair is in contact.
  bool stateValid(const double* q, CostWorkspace& ws) const;
  /// Eq. 4 for the straight segment qa -> qb.
  SegmentCost segmentCost(const double* qa, const double* qb, CostWorkspace& ws) const;
  /// The first half of segmentCost(): validity and clearance (Algorithm 4 and the
  /// self-collision bisection); `cost` holds the weighted clearance and a deviation of 0.
  SegmentCost segmentValidity(const double* qa, const double* qb, CostWorkspace& ws) const;
  /// Validity only (issue 15): true when the segment is proven free of obstacles and of
  /// self-contact (SegmentClearance::obstacleFree() and selfCollisionFree()), with no
  /// clearance value. Agrees with segmentValidity().valid.
  bool segmentFree(const double* qa, const double* qb, CostWorkspace& ws) const;
  /// Algorithm 4's weighted clearance of a segment alone (0 when it finds a contact), for a
  /// segment segmentFree() has accepted and whose cost is wanted later.
  double segmentClearance(const double* qa, const double* qb, CostWorkspace& ws) const;
  /// The second half: the worst awareness deviation along the segment.
  double segmentAwareness(const double* qa, const double* qb, CostWorkspace& ws) const;
  /// Eq. 7 along a path of waypoints (each of dof values, group order). A path of one
  /// waypoint has no segment and costs identity().
  PathCost pathCost(const std::vector<Eigen::VectorXd>& waypoints, CostWorkspace& ws) const;

  const SegmentClearance& clearance() const { return clearance_; }

 private:
  const SegmentClearance& clearance_;
  const SegmentAwareness& awareness_;
};

class CostWorkspace {
 public:
  explicit CostWorkspace(const SegmentClearance& clearance);
  ~CostWorkspace();
  struct Data;
  Data& data() { return *data_; }

 private:
  std::unique_ptr<Data> data_;
};

}  // namespace safeplan
