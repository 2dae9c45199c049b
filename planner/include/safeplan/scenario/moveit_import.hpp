#pragma once
// MoveIt planning problems as safeplan scenarios (issue 12): MotionBenchMaker's problems and
// any MoveIt user's scenes, through `safeplan import`.
//
// Read here:
//  - a moveit_msgs/PlanningScene as YAML: world.collision_objects (id; optional header.frame_id
//    and pose; primitives box [x y z], sphere [r], cylinder [height, radius] with their
//    primitive_poses, orientation as [x, y, z, w]) and robot_state.joint_state;
//  - MoveIt's text `.scene` format (the scene name, then per object `* name`, optionally its
//    pose as a position line and a quaternion line, the shape count, and per shape its type,
//    its dimensions, position, quaternion (x y z w) and colour; `.` ends the file);
//  - a moveit_msgs/MotionPlanRequest as YAML: start_state.joint_state, group_name and the
//    first goal constraint's joint_constraints.
// Frames: an object's frame is "" (the scene's, which is the robot's root), the URDF's root
// link, or another URDF link, placed by forward kinematics at the scene's robot state;
// anything else is an error naming the frame. Cones, planes and meshes are refused, naming the
// object. Every pose the scenario gets is in the robot's root frame.
#include <map>
#include <string>
#include <vector>

#include "safeplan/geometry/obstacle.hpp"
#include "safeplan/model/robot_model.hpp"

namespace safeplan {

struct MoveItProblem {
  std::string scene_name;
  std::vector<Obstacle> obstacles;       ///< root frame, category object
  std::map<std::string, double> state;   ///< joint -> position from the scene's robot state, then the request's start
  std::map<std::string, double> goal;    ///< the request's joint constraints
  std::string group;                     ///< the request's group_name ("" without a request)
};

/// Reads a scene (YAML, or the text format when the file name ends in `.scene`) against the
/// robot it is for. Throws InputError naming the file, the line and the field.
MoveItProblem readMoveItScene(const std::string& path, const RobotModel& model);

/// Adds a request's start state (over the scene's robot state), goal and group.
void readMoveItRequest(const std::string& path, const RobotModel& model, MoveItProblem& problem);

/// The tip links of a MoveIt group of Baxter's (both_arms: right_gripper and left_gripper;
/// right_arm; left_arm), or an empty list for another name.
std::vector<std::string> baxterGroupTips(const std::string& group);

/// [m] The planner.exact_below an imported scenario gets (scenario.hpp).
inline constexpr double kImportedExactBelow = 0.01;

/// The problem as the text of a scenario file: the robot (`urdf` as the file is to name it,
/// `base`, `tips`), the start (every joint of the URDF, from the state, 0 where it gives
/// none), the goal (the group's joints: the goal's where it gives them, else the start's), the
/// obstacles, and `planner: {exact_below: kImportedExactBelow}`. Throws std::invalid_argument
/// for a goal joint the group does not move (and for tips that make no group, as JointGroup
/// does).
std::string scenarioYaml(const MoveItProblem& problem, const RobotModel& model, const std::string& urdf,
                         const std::string& base, const std::vector<std::string>& tips);

}  // namespace safeplan
