#pragma once
// The scenario file (YAML): a scene (robot and obstacles, scene.hpp) extended with the task
// and the people in it. All poses in the robot's root frame, metres, radians, seconds.
//
//   robot: {urdf: PATH, base: LINK, tips: [LINK, ...]}
//   start: {JOINT: VALUE, ...}              # every joint of the group; others optional (else 0)
//   goal:                                   # either joint values ...
//     joints: {JOINT: VALUE, ...}
//   goal:                                   # ... or an end-effector pose
//     pose: {link: LINK (default: the first tip), position: [x, y, z], rpy: [r, p, y] | quaternion: [x, y, z, w],
//            position_tolerance: 0.01, orientation_tolerance: 0.1}   # [m], [rad]; >= pi: any orientation
//   obstacles: [...]                        # as in scene files
//   floor_z: -0.92                          # floor height, for the people (default -0.92)
//   humans:
//     - name: alice                         # parametric: humans/ builds the parts
//       height: 1.75
//       feet: [x, y]
//       heading: 3.14159                    # about +z, 0 = facing +x
//       left_arm: {shoulder_flexion: 0, shoulder_abduction: 0, elbow_flexion: 0}
//       right_arm: {...}
//       head: {yaw: 0, pitch: 0}            # pitch > 0 looks down
//       timeline:                           # optional keyframes, played by the simulation
//         - {time: 0, feet: [x, y], heading: h, left_arm: {...}, right_arm: {...}, head: {...}}
//     - name: bob                           # explicit: parts as obstacles, gaze = head +x
//       parts: [{name: ..., category: head|torso|limb, shape: ..., ...}]
//       head_pose: {position: [x, y, z], rpy: [r, p, y]}
//   awareness: {threshold: 2.0, resolution: 0.02}
//   planner: {alpha: [0.7, 0.3], epsilon: 0.01, sphere_tolerance: 0.01, exact_below: 0, time: 1.0,
//             threads: 0, seed: 1, snapshot_time: 0}
//   simulation: {duration: 0, camera: {position: [x, y, z], target: [x, y, z], fov: 0.9}}
//     balloons: [{balloon: OBSTACLE, rod: OBSTACLE, mass: 0.02, stiffness: 1.0, damping: 0.05}]
//                                           # a sphere held by a cylinder; dynamic in the simulation
//
// loadScenario() checks it strictly: unknown keys, wrong types, missing fields, joints out
// of their limits, a start or goal configuration in collision (exact model: with the
// obstacles, the people or the robot itself). Each is an InputError naming the file, the
// line and the field. What depends on the planner's model is checked by plan(): a start or
// goal inside the sphere model's tolerance of an obstacle, a goal pose that no valid
// configuration reaches (the same kind of error, at start_location / goal_location).
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safeplan/base/error.hpp"
#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/safety/awareness.hpp"
#include "safeplan/humans/human_model.hpp"
#include "safeplan/humans/timeline.hpp"
#include "safeplan/model/inverse_kinematics.hpp"
#include "safeplan/scenario/scene.hpp"

namespace safeplan {

struct GoalSpec {
  enum class Kind { Joints, Pose };
  Kind kind = Kind::Joints;
  Eigen::VectorXd joints;  ///< Kind::Joints: group order; empty for a pose goal (plan() solves the IK)
  PoseGoal pose;           ///< Kind::Pose only
};

/// [s] The longest planning time a scenario, a batch or `plan --time` may ask for (11.6
/// days). A budget is something a run ends by: infinity or 1e300 made `plan` run until killed,
/// which the limits of issue 13 (item 10: "budgets must hold") rule out.
inline constexpr double kLongestPlanningTime = 1e6;
/// The one rule for a planning time, wherever it is read: above 0 s, at most kLongestPlanningTime.
inline bool allowedPlanningTime(double seconds) { return seconds > 0.0 && seconds <= kLongestPlanningTime; }
/// What a file's reader says of a planning time that breaks it.
std::string planningTimeExpected();

/// The one rule for a steering step [rad] (joint-space Euclidean length of a tree's
/// extension), wherever it is read: finite and at least 1e-3 rad, a floor because at 1e-6 rad
/// one connection attempt took millions of steps between two checks of the time budget
/// (issue 13, item 10).
inline bool allowedSteeringStep(double rad) { return rad >= 1e-3 && std::isfinite(rad); }
/// What a file's reader says of a steering step that breaks it.
std::string steeringStepExpected();

struct PlannerSettings {
  double alpha_clearance = 0.7;  ///< alpha_1 of Eq. 2
  double alpha_awareness = 0.3;  ///< alpha_2, alpha_1 + alpha_2 = 1
  double epsilon = 0.01;         ///< [m] clearance accuracy (Algorithm 4)
  /// [m] covering tolerance of the planner's sphere model (the scenario's engine): the spheres
  /// reach at most this far outside the links. Finer tolerances cost spheres (time per check);
  /// coarser ones close gaps that the exact model leaves open, such as a grasp's.
  double sphere_tolerance = 0.01;
  /// [m] pairs of the planner's sphere model nearer than this are measured with the exact
  /// model (DistanceEngineOptions::exact_below), so that contact is decided by the real
  /// geometry and a gap narrower than the sphere tolerance stays open. 0: spheres only, the
  /// default of a written scenario (the shipped ones' figures are of that model); `safeplan
  /// import` writes 0.01, as a grasp leaves the fingers about 1.5 cm from the object.
  double exact_below = 0.0;
  double time = 1.0;             ///< [s] planning time
  int threads = 0;               ///< 0: one per core
  std::uint64_t seed = 1;
  double snapshot_time = 0.0;    ///< [s] the people's timelines are sampled here for planning
  /// [rad] steering step of every RRT-family planner; unset: the planners' default
  /// (omplx::kDefaultRange). A scenario sets it where its clutter asks for a shorter one.
  std::optional<double> range;
};

struct Camera {
  Eigen::Vector3d position = Eigen::Vector3d(2.6, -2.2, 1.2);  ///< root frame [m]
  Eigen::Vector3d target = Eigen::Vector3d(0.6, -0.5, 0.1);    ///< root frame [m]
  double fov = 0.9;                                             ///< vertical field of view [rad]
};

/// A balloon of the scene on a rod (issue 5): standing on the floor (the rod below it) or hung
/// from the ceiling (the rod, a string, above it). The planner sees two fixed obstacles; the
/// simulation makes them one light dynamic body hinged at the rod's anchor, which a torsional
/// spring holds in its rest pose, so that the balloon swings when touched.
struct BalloonSpec {
  std::size_t balloon = 0;  ///< index into Scene::obstacles: a sphere
  std::size_t rod = 0;      ///< index into Scene::obstacles: a cylinder with one end at the balloon's surface
  double mass = 0.02;       ///< [kg], balloon and rod together
  double stiffness = 1.0;   ///< [N m / rad] of the spring that holds the rod in its rest direction
  double damping = 0.05;    ///< [N m s / rad]
};

/// The ends of a balloon's rod in the root frame: `holder` is the end nearer the balloon's
/// centre (it must reach the balloon's surface), `anchor` the other (where the rod is fixed:
/// the floor, or the ceiling for a hung balloon).
struct RodEnds {
  Eigen::Vector3d root_p_holder;
  Eigen::Vector3d root_p_anchor;
};
RodEnds rodEnds(const Obstacle& rod, const Obstacle& balloon);

struct SimulationSettings {
  double duration = 0.0;  ///< [s]; 0: as long as the plan takes
  Camera camera;
  std::vector<BalloonSpec> balloons;
};

/// A person in the scenario: as the planner sees them, and how they move when scripted.
/// One struct, so that a person's model and timeline cannot come apart.
struct ScenarioHuman {
  humans::HumanModel model;                  ///< at planner.snapshot_time
  std::optional<humans::Timeline> timeline;  ///< set when scripted: played by the simulation
};

struct Scenario {
  Scene scene;                ///< robot, group, self-collision exemptions, objects
  Eigen::VectorXd reference;  ///< every robot joint: start values (joints outside the group too)
  Eigen::VectorXd start;      ///< group order
  GoalSpec goal;
  InputLocation start_location, goal_location;  ///< where start and goal stand in the file, for errors
  std::vector<ScenarioHuman> humans;  ///< in file order
  double floor_z = -0.92;
  AwarenessOptions awareness;
  PlannerSettings planner;
  SimulationSettings simulation;

  /// The distance engine of allObstacles() at the reference configuration (default options:
  /// the sphere model's 1 cm tolerance), built once by loadScenario() and shared by
  /// everything that judges this scenario in the process: the loading checks, plan() and the
  /// simulation's measurement. The simulation moves its obstacles while it runs
  /// (DistanceEngine::setObstaclePoses) and puts them back, so planning and simulating one
  /// scenario never overlap in time. After editing the obstacles or people, rebuildEngine().
  std::shared_ptr<DistanceEngine> engine;

  /// The objects and every person's parts: what the distance engine sees.
  std::vector<Obstacle> allObstacles() const;
  /// Head and gaze of every person, for the awareness objective.
  std::vector<Viewer> viewers() const;
};

Scenario loadScenario(const std::string& path);
/// The same from the text of a scenario file (a batch's varied scenario, issue 11): errors
/// name `source`, and relative paths in it (robot.urdf) are taken from source's folder.
Scenario parseScenario(const std::string& text, const std::string& source);

/// (Re)builds scenario.engine from its current objects, people, reference configuration,
/// planner.sphere_tolerance and planner.exact_below.
void rebuildEngine(Scenario& scenario);
/// Sets planner.sphere_tolerance and rebuilds the engine. Throws SettingError (setting
/// "sphere_tolerance"), changing nothing, unless tolerance is within
/// [kMinSphereTolerance, kMaxSphereTolerance].
void setSphereTolerance(Scenario& scenario, double tolerance);
/// [m] The sphere tolerances a scenario may ask for: below 1 mm a Baxter link needs tens of
/// thousands of spheres; above 5 cm the model closes the gaps every shipped scenario leaves.
inline constexpr double kMinSphereTolerance = 0.001, kMaxSphereTolerance = 0.05;
/// Sets planner.exact_below and rebuilds the engine. Throws SettingError (setting
/// "exact_below"), changing nothing, unless distance is within [0, kMaxExactBelow].
void setExactBelow(Scenario& scenario, double distance);
/// [m] The largest exact_below a scenario may ask for: beyond a few centimetres most pairs of
/// a cluttered scene would be measured exactly, at about a hundred times the spheres' cost.
inline constexpr double kMaxExactBelow = 0.05;
/// scenario.engine after checking the precondition that it matches allObstacles() (names,
/// shapes, poses, weights); throws std::logic_error when the scenario was edited without
/// rebuildEngine().
const std::shared_ptr<DistanceEngine>& checkedEngine(const Scenario& scenario);

/// What the command-line tools need from either kind of file: the robot and its group,
/// everything to keep clear of (objects and people's parts), the people as viewers.
struct World {
  Scene scene;
  std::vector<Obstacle> obstacles;  ///< objects and human parts
  std::vector<Viewer> viewers;
  AwarenessOptions awareness;
  std::shared_ptr<DistanceEngine> engine;  ///< of `obstacles` (a scenario's own, shared)
  std::optional<Scenario> scenario;  ///< set when the file is a scenario
};

/// A scenario file (one with a `start` key) or a scene file.
World loadWorld(const std::string& path);

}  // namespace safeplan
