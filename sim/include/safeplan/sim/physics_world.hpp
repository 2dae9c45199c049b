#pragma once
// The Bullet world of the physics harness (issue 5). Frames: the Bullet world frame IS the
// robot's URDF root frame (`base`: x forward, y left, z up); every pose here is in it.
//
//  - Robot: a btMultiBody with a fixed base built from the project's RobotModel (Debian's
//    Bullet has no URDF importer). Links joined by fixed joints are merged into one body
//    (masses, centres of mass and inertias combined with the parallel-axis theorem, collision
//    primitives in one compound), so the multibody has one link per joint of the group; each
//    keeps the URDF mass and inertia. Joints outside the group (no plan moves them) are fixed
//    at the scenario's reference. Every group joint has a motor (btMultiBodyJointMotor,
//    impulse bounded by the URDF effort) tracking targets; the URDF joint damping acts as a
//    torque -d qdot. Joint limits are not enforced: the trajectory stays within them.
//  - Floor: a static plane at the scenario's floor_z.
//  - Objects: static, except the balloons the scenario names (simulation.balloons): the
//    balloon sphere and its rod are one light dynamic body, hinged at the rod's anchor (its
//    end away from the balloon: the floor, or the ceiling for a hung balloon; a point-to-point
//    constraint to the world) and held in its rest pose by a torsional spring-damper.
//  - People: every part of every person is a kinematic body; scripted people follow their
//    timelines (played from planner.snapshot_time at simulated time 0).
// The header keeps Bullet out of its users (pimpl), and Bullet itself is a module loaded when
// the first world is made (sim/src/physics_module.hpp), so that only processes that simulate load it.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/humans/human_model.hpp"
#include "safeplan/geometry/obstacle.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace safeplan::sim {

struct PhysicsOptions {
  double physics_rate = 1000.0;        ///< [Hz]: fixed physics step 1/rate
  double gravity = 9.81;               ///< [m/s^2], along -z
  /// Joint motors aim at v_target + position_gain * (q_target - q) / step: the share of the
  /// position error corrected per physics step (Bullet's velocity-level motor).
  double motor_position_gain = 0.1;
  double motor_velocity_gain = 1.0;
  /// [m] Bullet collision margin of boxes, cylinders and convex hulls (spheres and capsules
  /// are exact; a hull is first shrunk by it, so that the margin does not inflate it). The
  /// margin rounds edges and corners, so it bounds the distance error there; the thinnest rod
  /// (5 mm radius) must stay larger than it.
  double shape_margin = 0.0005;
};

/// A robot link touching something during one physics step.
struct Contact {
  std::string link;      ///< URDF link of the robot
  std::string other;     ///< obstacle or human part name, or "floor"
  double impulse = 0.0;  ///< [N s] normal impulse the solver applied
};

class PhysicsWorld {
 public:
  /// `scenario` must outlive the world. Starts at the scenario's start configuration (the
  /// other joints at its reference), at rest, with the people at t = 0.
  explicit PhysicsWorld(const Scenario& scenario, PhysicsOptions options = {});
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  const Scenario& scenario() const;
  const PhysicsOptions& options() const;
  double time() const;      ///< [s] simulated since the start
  double timeStep() const;  ///< [s] one physics step

  /// Puts the group's joints at q (group order) and the other joints at the reference, at
  /// rest, and makes that the motors' target. Balloons and people stay where they are.
  void resetRobot(const Eigen::VectorXd& q);
  /// Motor targets of the group's joints (group order) [rad], [rad/s].
  void setTargets(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot);
  /// One physics step: the people move to their posture at the new time, then Bullet steps.
  void step();

  Eigen::VectorXd groupPositions() const;   ///< [rad], group order
  Eigen::VectorXd groupVelocities() const;  ///< [rad/s], group order

  /// Pose of every URDF link (RobotModel::links() order) in the root frame.
  const std::vector<Eigen::Isometry3d>& linkPoses() const;
  /// Everything to keep clear of at its current pose, in Scenario::allObstacles() order:
  /// the objects, then every person's parts.
  const std::vector<Obstacle>& obstacles() const;
  /// The people now (same order as Scenario::humans).
  const std::vector<humans::HumanModel>& humans() const;
  /// Balloon i (Scenario::simulation.balloons order): centre now and at rest, root frame [m].
  Eigen::Vector3d balloonCentre(std::size_t i) const;
  Eigen::Vector3d balloonRestCentre(std::size_t i) const;
  /// The robot's contacts during the last step, one entry per (link, other) with the summed impulse.
  const std::vector<Contact>& contacts() const;

  /// Signed distance [m] between the collision primitives of URDF link `link` and obstacle
  /// `obstacle` (obstacles() index) at their current poses, from Bullet's closest points
  /// (GJK; EPA penetration depth when they overlap, then negative). +inf for a link without
  /// collision geometry. Bullet's GJK stops early (a support point within 1 cm of an earlier
  /// one): a few millimetres off at worst, so this is a cross-check of the world's shapes; the
  /// measurement uses the distance engine (measurement.hpp).
  double closestDistance(int link, std::size_t obstacle) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace safeplan::sim
