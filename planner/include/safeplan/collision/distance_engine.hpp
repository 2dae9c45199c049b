#pragma once
// Distances between a joint group's links and the obstacles around it, and
// self-collision, per configuration (paper §6.1).
//
// Two models of the robot's links:
//  - Exact:   FCL distances between each link primitive and each obstacle;
//  - Spheres: each link primitive covered by spheres (sphere_cover.hpp) and distances from
//             the spheres to the exact obstacle shapes. Conservative: never larger than
//             the exact distance, and smaller by at most the covering tolerance.
//             obstacleDistances() evaluates most pairs of this model in single precision,
//             one obstacle per SIMD lane, and subtracts a bound on the rounding; the covers
//             are built a little inside the tolerance so that this stays within it.
// Queries do not change the engine, so threads can share it; all per-query state lives in a
// DistanceWorkspace (one per thread). Only setObstaclePoses() changes it, while no query runs.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "safeplan/collision/motion_bound.hpp"
#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/geometry/obstacle.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/model/self_collision.hpp"

namespace safeplan {

enum class DistanceModel { Spheres, Exact };

/// "spheres" / "exact".
const char* distanceModelName(DistanceModel model);

struct DistanceEngineOptions {
  double sphere_tolerance = 0.01;  ///< [m] covering tolerance of the Spheres model
  /// [m] A primitive thinner than twice sphere_tolerance (its smallest half-extent below it)
  /// is covered at this tolerance when it is finer. At 1 cm a gripper's 1 cm fingers would be
  /// covered three times as thick and close a grasp's gap that the real fingers leave
  /// (MotionBenchMaker's goals keep 1-2 cm round a can). Convex pieces keep sphere_tolerance.
  double thin_part_tolerance = 0.003;
  /// [m] Spheres model: a (link slot, obstacle) pair whose sphere distance is below this is
  /// measured with the exact model instead (FCL, as DistanceModel::Exact), so that near
  /// contact, where the cover's tolerance would decide, the exact geometry does: every
  /// collision verdict is the exact model's, and a passage the real links clear stays open.
  /// Farther pairs keep the spheres' value (at most the tolerance below exact), which is all
  /// a clearance cost or a motion bound needs there. 0: spheres only (the cover's own values).
  double exact_below = 0.0;
  Eigen::VectorXd reference;       ///< values of the joints outside the group (empty: 0)
  /// obstacleDistances() with the Spheres model runs its single-precision loop with
  /// AVX-512 when the processor has it (false: the portable loop, for comparisons).
  bool allow_avx512 = true;
};

/// A link slot: an index into DistanceEngine::linkSlots() (the links that move with the
/// group and have collision geometry), which is not a URDF link index (RobotModel::links(), a
/// plain int); DistanceEngine::linkOf() turns one into the other. A type of its own, so that
/// neither can be read as the other.
struct LinkSlot {
  int value = -1;  ///< -1: no slot
  constexpr bool valid() const { return value >= 0; }
  constexpr std::size_t index() const { return static_cast<std::size_t>(value); }
  constexpr bool operator==(const LinkSlot&) const = default;
};

/// Result of one query. Distances are signed: <= 0 means contact or penetration.
struct DistanceReport {
  /// Distance of (link slot l, obstacle o) at pair_distance[l * obstacle_count + o].
  std::vector<double> pair_distance;
  std::size_t obstacle_count = 0;
  double min_distance = 0.0;   ///< +inf when there is no pair
  LinkSlot closest_link_slot;  ///< not valid() when there is no pair
  int closest_obstacle = -1;
  bool in_collision = false;   ///< any link-obstacle pair at distance <= 0
  bool self_collision = false; ///< any checked self pair in contact (always decided exactly)
  std::pair<int, int> self_collision_pair{-1, -1};  ///< link indices of the first colliding pair

  double distance(std::size_t link_slot, std::size_t obstacle) const {
    return pair_distance[link_slot * obstacle_count + obstacle];
  }
};

class DistanceWorkspace;

class DistanceEngine {
 public:
  /// `model` and `group` must outlive the engine (it keeps references). Obstacle poses are
  /// in the robot root frame. Throws std::invalid_argument for a non-positive tolerance.
  DistanceEngine(const RobotModel& model, const JointGroup& group, std::vector<Obstacle> obstacles,
                 const std::vector<SelfCollisionExemption>& exemptions,
                 DistanceEngineOptions options = {});
  ~DistanceEngine();
  DistanceEngine(const DistanceEngine&) = delete;
  DistanceEngine& operator=(const DistanceEngine&) = delete;

  const RobotModel& model() const { return model_; }
  const JointGroup& group() const { return group_; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }

  /// Moves the obstacles without rebuilding the engine (the simulation's people and balloons,
  /// each control step): obstacles()[o] gets the pose root_T_obstacle[o], in the robot root
  /// frame; shapes, names and categories stay. Everything derived from the poses follows (the
  /// obstacles' kernels for the sphere loops and the bounds, the single-precision lanes and
  /// their rounding margin, the FCL objects of the exact model), so that every query
  /// afterwards gives exactly what an engine built at these poses would give. Workspaces
  /// made before stay valid. No allocation.
  /// Precondition: not thread-safe; no query (with any workspace) may run concurrently.
  /// Throws std::invalid_argument, changing nothing, unless there is one pose per obstacle.
  void setObstaclePoses(const std::vector<Eigen::Isometry3d>& root_T_obstacle);

  /// Link slots: the links that move with the group and have collision geometry.
  const std::vector<int>& linkSlots() const { return link_slots_; }
  /// The URDF link index of a slot (precondition: slot.valid() and within linkSlots()).
  int linkOf(LinkSlot slot) const { return link_slots_[slot.index()]; }
  /// The URDF name of a slot's link (same precondition).
  const std::string& linkName(LinkSlot slot) const { return model_.links()[static_cast<std::size_t>(linkOf(slot))].name; }
  /// Checked self-collision pairs (link indices).
  const std::vector<std::pair<int, int>>& selfCollisionPairs() const { return self_pairs_; }
  /// Number of spheres of the Spheres model, over all link slots.
  std::size_t sphereCount() const;
  double sphereTolerance() const { return options_.sphere_tolerance; }
  /// The loop obstacleDistances() uses for the Spheres model: "float-avx512",
  /// "float-portable", or "double" when no obstacle qualifies for the single-precision one
  /// at the current obstacle poses (one many metres away from the robot does not).
  const char* sphereLoopName() const;
  /// [m] The bound on the single-precision loop's rounding error, which obstacleDistances()
  /// subtracts from its results (0 with the double loop).
  double singlePrecisionMargin() const;
  /// Values of all robot joints used for the joints outside the group.
  const Eigen::VectorXd& referenceConfiguration() const { return options_.reference; }
  const DistanceEngineOptions& options() const { return options_; }

  /// A workspace sized for this engine (allocates once).
  std::unique_ptr<DistanceWorkspace> makeWorkspace() const;

  /// Link-obstacle distances and self-collision at group configuration q (group order).
  /// No allocation once `report` and `ws` have been used once.
  void evaluate(const double* q, DistanceModel model, DistanceWorkspace& ws,
                DistanceReport& report) const;

  /// Link-obstacle distances only (no self-collision). Same guarantees as evaluate().
  /// With the Spheres model, a pair apart by more than twice singlePrecisionMargin() gets
  /// the single-precision value minus that margin: at most 2 x the margin below the
  /// double-precision value of pairDistance(), never above it. Every other pair (contact
  /// included) gets exactly pairDistance()'s value, so both agree on every collision.
  void obstacleDistances(const double* q, DistanceModel model, DistanceWorkspace& ws,
                         DistanceReport& report) const;

  /// Validity only (issue 15): true when the Spheres model proves every (link slot, obstacle)
  /// pair apart at q, by the slots' sphere trees (sphere_tree.hpp) against the obstacles'
  /// exact shapes, descending only where a bound is not yet positive. False when it cannot,
  /// which is not a contact: obstacleDistances() then decides. A true answer agrees with
  /// obstacleDistances(q, Spheres).in_collision == false, exact_below included (an exact
  /// distance is never below the spheres'). No allocation.
  bool provesObstaclesApart(const double* q, DistanceWorkspace& ws) const;

  /// Lower bounds on every (link slot, obstacle) distance of the Spheres model at q
  /// (pairDistance()'s, in pair_distance order; `out` has linkSlots().size() x
  /// obstacles().size() entries): each slot's sphere tree's root sphere against the box round
  /// the obstacle, four obstacles at a time. Cheaper and looser than obstacleDistanceBounds();
  /// for the validity-only motion check. No allocation.
  void obstacleScreenBounds(const double* q, DistanceWorkspace& ws, double* out) const;

  /// A lower bound on pairDistance(q, slot, obstacle, Spheres): the slot's sphere tree against
  /// the obstacle's exact shape, refined only where a bound is at most `need` [m]; where it is
  /// not positive, pairDistance()'s own value (so that contact is decided as that decides it,
  /// exact_below included). No allocation.
  double obstaclePairBound(const double* q, std::size_t slot, std::size_t obstacle, DistanceWorkspace& ws,
                           double need) const;

  /// Self-collision only, decided exactly: the sphere model proves the pairs apart that it
  /// can (their spheres' trees, sphere_tree.hpp), FCL decides the rest.
  bool selfCollision(const double* q, DistanceWorkspace& ws,
                     std::pair<int, int>* colliding_pair = nullptr) const;

  /// Several states at once (issue 15, "several states per call"): qs holds `count`
  /// configurations, row-major (count x group().dof()). Four states share each screen, one
  /// per SIMD lane (the spheres round the links' trees, the boxes round fixed links and
  /// obstacles), each with its own forward kinematics; a pair a lane leaves unsettled is
  /// settled for that state as the single-state calls do. Same verdicts as the single-state
  /// calls, state by state: selfCollisions() sets has_contact[k] to selfCollision(state k);
  /// provesObstaclesApart() sets apart[k] to provesObstaclesApart(state k). No allocation;
  /// the workspace's kinematics() may be left at any of the states.
  static constexpr std::size_t kStateLanes = 4;
  void selfCollisions(const double* qs, std::size_t count, DistanceWorkspace& ws, std::uint8_t* has_contact) const;
  void provesObstaclesApart(const double* qs, std::size_t count, DistanceWorkspace& ws, std::uint8_t* apart) const;

  /// Signed distance of one (link slot, obstacle) pair at q, in double precision (see
  /// obstacleDistances() for how its entries relate). No allocation.
  double pairDistance(const double* q, std::size_t slot, std::size_t obstacle, DistanceModel model,
                      DistanceWorkspace& ws) const;

  /// The same with the link's pose given (root frame) instead of q: no forward kinematics.
  double pairDistanceAt(const Eigen::Isometry3d& root_T_link, std::size_t slot, std::size_t obstacle,
                        DistanceModel model, DistanceWorkspace& ws) const;

  /// Lower bounds on every (link slot, obstacle) distance at q, in pair_distance order:
  /// the distance of a sphere enclosing all of the slot's spheres. About as cheap as
  /// forward kinematics; for deciding which pairs need a real distance. `out` is resized.
  void obstacleDistanceBounds(const double* q, DistanceWorkspace& ws, std::vector<double>& out) const;

  /// Appendix A, Eq. 10: an upper bound lambda on how far any point of link slot `slot`
  /// (its spheres, hence its primitives) moves along the straight joint-space segment from
  /// qa to qb; along q(t) = qa + t (qb - qa) no point moves farther than t * lambda from
  /// where it is at qa. The derivation is at appendMotionCoefficients().
  double motionBound(std::size_t slot, const double* qa, const double* qb) const;

  /// A lower bound on the distance of checked self pair `pair` (selfCollisionPairs() index)
  /// at q; <= 0 means contact (decided exactly). The sphere model (issue 15): the moving links'
  /// sphere trees against each other, or against the primitives of a link fixed to the base
  /// (at the reference configuration), refined only where a bound is at most `need` [m], so
  /// the result is either above `need` or the spheres' own distance. Where the spheres touch,
  /// the exact model: per primitive pair the bounding-sphere distance when positive, else the
  /// FCL signed distance. For the continuous self-collision check, which needs a bound above
  /// what Eq. 10 asks of it and no more.
  double selfPairDistanceBound(const double* q, std::size_t pair, DistanceWorkspace& ws, double need = 0.0) const;

  /// Lower bounds on every checked self pair's distance at q (out[p], selfCollisionPairs()
  /// order, out sized by the caller) from one pass over the pairs: the spheres round the two
  /// links' trees, or a tree's sphere against the box round a link fixed to the base, and for
  /// a tabulated pair (selfPairTabulated()) its table's bound where that is higher; -inf
  /// for a pair without spheres. A bound <= 0 is no contact, only no proof:
  /// selfPairDistanceBound() decides. The validity-only proofs' first look at a segment's
  /// ends. No allocation.
  void selfPairScreenBounds(const double* q, DistanceWorkspace& ws, double* out) const;

  /// Whether self pair `pair` has a table: a pair that one or two joints move apart (those
  /// below its links' common ancestor) and that the first screen leaves in at least a tenth
  /// of the states spread over the limits; per cell of those joints a lower bound on its
  /// sphere-model distance anywhere in the cell, which the self checks look up before they
  /// descend the spheres (collision/pair_table.hpp).
  bool selfPairTabulated(std::size_t pair) const;
  /// True when tabulated self pair `pair`'s table proves it apart everywhere on the straight
  /// joint-space segment qa -> qb (every cell the segment crosses bounds it above 0); false
  /// where it has no table or the table proves nothing. No forward kinematics, no allocation.
  bool selfPairTableProvesApart(std::size_t pair, const double* qa, const double* qb) const;

  /// Eq. 10 for a self pair, relative: how much the pair's distance can change along the
  /// segment, from the joints below the two links' common ancestor only (a joint above both
  /// moves them rigidly together), each joint's term from the link it moves.
  double selfPairMotionBound(std::size_t pair, const double* qa, const double* qb) const;
  /// selfPairMotionBound() for every checked self pair at once (out[p], sized by the caller):
  /// one vector loop over the pairs per joint. No allocation.
  void selfPairMotionBounds(const double* qa, const double* qb, double* out) const;

  /// Upper bounds on how far slot s's points (its spheres) are from group joint j's axis at
  /// q, out[s * dof + j] (linkSlots().size() x dof entries), each at most Eq. 10's R_j: 0
  /// where j does not move the slot, R_j for a prismatic joint. The ends' part of SegmentTravel
  /// (motion_bound.hpp). No allocation.
  void axisDistances(const double* q, DistanceWorkspace& ws, double* out) const;
  /// axisDistances() a slot at a time, for callers that need a few rows: axisFrame() takes
  /// what every row reads at q from one forward kinematics (the group's joint axes, dof of
  /// them, and each slot's tree centre, linkSlots().size() of them, root frame), axisRow()
  /// makes slot `slot`'s row (dof entries) from it, the same numbers as axisDistances().
  /// No allocation.
  void axisFrame(const double* q, DistanceWorkspace& ws, JointAxis* axes, Eigen::Vector3d* centres) const;
  void axisRow(std::size_t slot, const JointAxis* axes, const Eigen::Vector3d* centres, double* row) const;
  /// The slots of self pair `pair`'s two links (-1 for a link that does not move with the
  /// group): the rows of axisDistances() that selfPairTravel() reads.
  std::pair<int, int> selfPairSlots(std::size_t pair) const { return self_pair_slots_[pair]; }

  /// Eq. 10 sharpened by the ends (SegmentTravel) for slot `slot` along qa -> qb, from
  /// axisDistances() at qa and at qb; its lambda is motionBound()'s.
  SegmentTravel slotTravel(std::size_t slot, const double* qa, const double* qb, const double* axis_a,
                           const double* axis_b) const;

  /// The same for self pair `pair`, relative as selfPairMotionBound() (whose value its lambda
  /// is): each joint below the links' common ancestor with the distances of the link it moves.
  SegmentTravel selfPairTravel(std::size_t pair, const double* qa, const double* qb, const double* axis_a,
                               const double* axis_b) const;

  /// Every checked self pair in contact at q (link indices), for diagnostics; allocates.
  std::vector<std::pair<int, int>> selfCollidingPairs(const double* q, DistanceWorkspace& ws) const;

  struct Impl;

 private:
  friend class DistanceWorkspace;
  // Calls on_contact(a, b) for each checked pair in contact until it returns false.
  template <class OnContact>
  void forEachSelfContact(const double* q, DistanceWorkspace& ws, OnContact on_contact) const;
  // The sphere model's lower bound on self pair `pair` at the workspace kinematics' current
  // configuration (see selfPairDistanceBound()); -inf when it has no spheres for the pair.
  double selfSphereBound(std::size_t pair, DistanceWorkspace& ws, double need) const;
  // The same at fk's configuration, with the slots' tree centres there (root frame).
  double selfSphereBoundAt(std::size_t pair, const Eigen::Isometry3d* root_T_link, const Eigen::Vector3d* tree_centre,
                           DistanceWorkspace& ws, double need) const;
  // provesObstaclesApart() at fk's configuration, with the slots' tree centres there.
  bool obstaclesApartAt(const GroupKinematics& fk, const Eigen::Vector3d* tree_centre, DistanceWorkspace& ws) const;
  // The lane kinematics of `ws` at states first .. first + count - 1 of qs (count <= 4), the
  // tree centres of each lane, and the centres in lanes (spare lanes repeat the last state).
  void placeStateLanes(const double* qs, std::size_t first, std::size_t count, DistanceWorkspace& ws) const;
  // The centres of the slots' sphere trees in the root frame, at the workspace kinematics'
  // configuration (once per configuration).
  void placeTreeCentres(DistanceWorkspace& ws) const;
  // The self pairs' tables (pair_table.hpp), made by the first self query that needs them:
  // ensureSelfPairTables() makes them unless they are made (thread-safe), tabulateSelfPairs()
  // makes them. selfPairScreenBounds() without the tables.
  void ensureSelfPairTables() const;
  void tabulateSelfPairs() const;
  void screenSelfPairs(const double* q, DistanceWorkspace& ws, double* out) const;
  const RobotModel& model_;
  const JointGroup& group_;
  std::vector<Obstacle> obstacles_;
  DistanceEngineOptions options_;
  std::vector<int> link_slots_;
  std::vector<std::pair<int, int>> self_pairs_;
  std::vector<double> motion_coefficients_;  // R_j per (slot, group joint), row per slot
  std::vector<std::pair<int, int>> self_pair_slots_;  // slot of each self pair's links, -1 if static
  std::vector<double> self_pair_motion_coefficients_;  // relative R_j per (self pair, group joint)
  std::unique_ptr<Impl> impl_;
};

/// Per-thread scratch space: forward kinematics and the spheres in the root frame.
class DistanceWorkspace {
 public:
  explicit DistanceWorkspace(const DistanceEngine& engine);
  ~DistanceWorkspace();
  GroupKinematics& kinematics() { return kinematics_; }
  const GroupKinematics& kinematics() const { return kinematics_; }

  struct Data;
  Data& data() { return *data_; }

 private:
  GroupKinematics kinematics_;
  std::unique_ptr<Data> data_;
};

}  // namespace safeplan
