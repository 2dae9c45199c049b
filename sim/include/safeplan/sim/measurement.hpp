#pragma once
// What the simulation measures at every control step (issue 5): the distance of every robot
// link to every obstacle and human part, the minimum per category (object, limb, torso, head)
// and weighted (paper §4.2), each person's awareness deviation from their current gaze
// (paper §4.3), and the robot's self-contacts (both arms: one arm touching the other).
//
// Distance source: the scenario's own distance engine (Scenario::engine, the one its loading
// checks and the planner used), Exact (FCL) by default, at the links' simulated poses and
// the obstacles' current poses (balloons swing, people walk): each measurement moves the
// engine's obstacles there (DistanceEngine::setObstaclePoses), and the Measurement puts them
// back where the scenario has them when it ends. So no planning of the same scenario may run
// while a simulation of it does. Bullet's closest points are not used for measuring
// (physics_world.hpp says why).
#include <array>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/physics_world.hpp"

namespace safeplan::sim {

/// A distance and the pair it belongs to (-1: no pair).
struct PairDistance {
  double distance = std::numeric_limits<double>::infinity();  ///< [m]
  int link = -1;      ///< URDF link index
  int obstacle = -1;  ///< PhysicsWorld::obstacles() index
};

struct StepMeasurement {
  /// Minimum distance per ObstacleCategory (index = static_cast<int>(category)).
  std::array<PairDistance, 4> category_min;
  /// Minimum of weight * distance over every pair (the weighted clearance); distance holds the
  /// weighted value.
  PairDistance weighted;
  /// Per person (Scenario::humans order): the worst deviation [rad] over the group's tips
  /// between their current gaze and the direction to the tip; 0 beyond the awareness threshold.
  std::vector<double> awareness;
  /// Per tip of the group (JointGroup::tipLinks() order; both arms: right_gripper,
  /// left_gripper): the worst deviation [rad] over the people at that tip. The maximum of
  /// these is the maximum of `awareness`.
  std::vector<double> tip_awareness;
  /// The checked self-collision pairs (URDF link indices, DistanceEngine::selfCollisionPairs())
  /// in contact at the simulated configuration, decided exactly: Bullet does not collide the
  /// robot with itself, so this is where one arm touching the other (or the body) is seen.
  std::vector<std::pair<int, int>> self_contacts;
};

class Measurement {
 public:
  /// `scenario` must outlive this; its engine must match it (checkedEngine()).
  explicit Measurement(const Scenario& scenario, DistanceModel model = DistanceModel::Exact);
  ~Measurement();  ///< the engine's obstacles back at the scenario's poses
  /// The engine's obstacles back at the scenario's poses, for a model that shares the engine
  /// to look at the scene as it was planned; measure() moves them again.
  void restoreScenarioPoses() const;
  Measurement(const Measurement&) = delete;
  Measurement& operator=(const Measurement&) = delete;

  DistanceModel model() const { return model_; }
  /// The measured links: those that move with the group and have collision geometry.
  const std::vector<int>& linkSlots() const;

  /// The minima are exact: a pair is evaluated unless a lower bound from enclosing spheres
  /// shows that it cannot lower its category's minimum or the weighted one.
  void measure(const PhysicsWorld& world, StepMeasurement& out) const;
  /// Every (link slot, obstacle) distance now, slot-major, none skipped.
  std::vector<double> allPairDistances(const PhysicsWorld& world) const;

 private:
  // The engine's obstacles to the world's current poses (no allocation once sized).
  void moveObstacles(const PhysicsWorld& world) const;
  double pair(const PhysicsWorld& world, std::size_t slot, std::size_t obstacle) const;
  const Scenario& scenario_;
  DistanceModel model_;
  std::shared_ptr<DistanceEngine> engine_;       // the scenario's
  std::vector<Eigen::Isometry3d> scenario_poses_;  // where the scenario has the obstacles
  mutable std::vector<Eigen::Isometry3d> poses_;   // scratch: the world's current poses
  std::unique_ptr<DistanceWorkspace> ws_;
  std::vector<Eigen::Vector3d> slot_centre_;  // enclosing sphere of each slot, link frame
  std::vector<double> slot_radius_;
  std::vector<double> obstacle_radius_;
  mutable std::vector<std::pair<double, std::size_t>> order_;  // (lower bound, pair) scratch
};

}  // namespace safeplan::sim
