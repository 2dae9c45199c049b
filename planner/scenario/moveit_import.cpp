#include "safeplan/scenario/moveit_import.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/base/input_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "safeplan/base/error.hpp"
#include "safeplan/base/yaml_reader.hpp"
#include "safeplan/model/joint_group.hpp"

namespace safeplan {
namespace {

using yaml::Field;

// A pose from position [x, y, z] and orientation [x, y, z, w] (MoveIt's order).
Eigen::Isometry3d poseOf(const Eigen::Vector3d& position, const Eigen::Vector4d& xyzw, const InputLocation& where) {
  if (!(xyzw.norm() > 1e-9)) where.fail("the orientation is not a quaternion (zero length)");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(xyzw[3], xyzw[0], xyzw[1], xyzw[2]).normalized().toRotationMatrix();
  t.translation() = position;
  return t;
}

Eigen::Isometry3d readPose(const Field& f) {
  f.requireMap({"position", "orientation"});
  const Eigen::Vector3d p = f.has("position") ? f.at("position").asVector3() : Eigen::Vector3d::Zero();
  Eigen::Vector4d q(0, 0, 0, 1);
  if (f.has("orientation")) {
    const auto v = f.at("orientation").asDoubles(4);
    q = Eigen::Vector4d(v[0], v[1], v[2], v[3]);
  }
  return poseOf(p, q, f.location());
}

// A MoveIt primitive as a shape: dimensions as shape_msgs/SolidPrimitive orders them.
Shape primitiveShape(const std::string& type, const std::vector<double>& d, const InputLocation& where) {
  auto need = [&](std::size_t n) {
    if (d.size() != n) where.fail("a " + type + " has " + std::to_string(n) + " dimensions, got " + std::to_string(d.size()));
    for (double x : d) {
      if (!(x > 0.0)) where.fail("dimensions must be positive lengths in metres");
    }
  };
  if (type == "box") {
    need(3);
    return Shape::box(Eigen::Vector3d(d[0], d[1], d[2]));
  }
  if (type == "sphere") {
    need(1);
    return Shape::sphere(d[0]);
  }
  if (type == "cylinder") {
    need(2);
    return Shape::cylinder(d[1], d[0]);  // [height, radius]
  }
  where.fail("shape '" + type + "' is not supported (box, sphere and cylinder are)");
}

// root_T_frame for an object's frame: the scene's (""), or a URDF link at the robot state.
Eigen::Isometry3d frameOf(const std::string& frame, const RobotModel& model, const std::map<std::string, double>& state,
                          const InputLocation& where) {
  if (frame.empty() || frame == model.rootLink()) return Eigen::Isometry3d::Identity();
  const int link = model.linkIndex(frame);
  if (link < 0) {
    where.fail("frame '" + frame + "' is neither the scene's nor a link of " + model.source() + " (root '" +
               model.rootLink() + "')");
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints().size()));
  for (std::size_t j = 0; j < model.joints().size(); ++j) {
    if (const auto it = state.find(model.joints()[j].name); it != state.end()) q[static_cast<Eigen::Index>(j)] = it->second;
  }
  std::vector<Eigen::Isometry3d> poses;
  model.computeLinkPoses(q, poses);
  return poses[static_cast<std::size_t>(link)];
}

bool isFixedJoint(const RobotModel& model, const std::string& name) {
  for (const Link& link : model.links()) {
    if (link.joint_type == JointType::Fixed && link.joint_name == name) return true;
  }
  return false;
}

// joint_state {name: [...], position: [...]} into `state`; every name must be a joint of the URDF.
void readJointState(const Field& f, const RobotModel& model, std::map<std::string, double>& state) {
  f.requireMap({"name", "position", "velocity", "effort", "header"});
  if (!f.has("name") && !f.has("position")) return;
  const Field names = f.at("name"), positions = f.at("position");
  const std::vector<std::string> n = names.asStrings();
  const std::vector<double> p = positions.asDoubles(0);
  if (n.size() != p.size()) positions.fail(std::to_string(p.size()) + " positions for " + std::to_string(n.size()) + " names");
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (model.jointIndex(n[i]) >= 0) {
      state[n[i]] = p[i];
    } else if (!isFixedJoint(model, n[i])) {
      names.at(i).fail("joint '" + n[i] + "' is not a joint of " + model.source());
    }
    // A joint the URDF has as fixed (Baxter's fingers, at their default opening in the
    // project's model) keeps the URDF's value: the state's is not a degree of freedom here.
  }
}

void readRobotState(const Field& f, const RobotModel& model, std::map<std::string, double>& state) {
  f.requireMap({"joint_state", "multi_dof_joint_state", "attached_collision_objects", "is_diff"});
  if (f.has("joint_state")) readJointState(f.at("joint_state"), model, state);
  if (f.has("attached_collision_objects") && f.at("attached_collision_objects").size() > 0) {
    f.at("attached_collision_objects").fail("attached objects are not supported");
  }
  if (f.has("multi_dof_joint_state")) {
    // The virtual joint that places the robot in the scene: identity, or the scene's frame
    // would not be the robot's root.
    const Field m = f.at("multi_dof_joint_state");
    m.requireMap({"header", "joint_names", "transforms", "twist", "wrench"});
    if (m.has("transforms")) {
      const Field ts = m.at("transforms");
      for (std::size_t i = 0; i < ts.size(); ++i) {
        const Field t = ts.at(i);
        t.requireMap({"translation", "rotation"});
        const Eigen::Vector3d p = t.has("translation") ? t.at("translation").asVector3() : Eigen::Vector3d::Zero();
        const auto r = t.has("rotation") ? t.at("rotation").asDoubles(4) : std::vector<double>{0, 0, 0, 1};
        if (p.norm() > 1e-9 || std::abs(std::abs(r[3]) - 1.0) > 1e-9) {
          t.fail("the robot's virtual joint must be the identity: the scene's frame is the robot's root");
        }
      }
    }
  }
}

void readYamlScene(const std::string& path, const RobotModel& model, MoveItProblem& out) {
  const Field root = yaml::loadFile(path);
  root.requireMap({"name", "robot_model_name", "robot_state", "world", "fixed_frame_transforms", "allowed_collision_matrix",
                   "link_padding", "link_scale", "object_colors", "is_diff"});
  if (root.has("name")) out.scene_name = root.at("name").asString();
  if (root.has("robot_state")) readRobotState(root.at("robot_state"), model, out.state);
  if (!root.has("world")) return;
  const Field world = root.at("world");
  world.requireMap({"collision_objects", "octomap"});
  if (!world.has("collision_objects")) return;
  const Field objects = world.at("collision_objects");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Field o = objects.at(i);
    o.requireMap({"id", "header", "pose", "primitives", "primitive_poses", "meshes", "mesh_poses", "planes", "plane_poses",
                  "operation", "type", "subframe_names", "subframe_poses"});
    const std::string id = o.at("id").asString();
    if (id.empty()) o.at("id").fail("an object needs an id");
    if (!ids.insert(id).second) o.at("id").fail("duplicate object id '" + id + "'");
    for (const char* unsupported : {"meshes", "planes"}) {
      if (o.has(unsupported) && o.at(unsupported).size() > 0) {
        o.at(unsupported).fail(std::string(unsupported) + " of object '" + id + "' are not supported");
      }
    }
    std::string frame;
    if (o.has("header")) {
      const Field h = o.at("header");
      h.requireMap({"frame_id", "stamp", "seq"});
      if (h.has("frame_id")) frame = h.at("frame_id").asString();
    }
    const Eigen::Isometry3d root_T_object =
        frameOf(frame, model, out.state, o.has("header") ? o.at("header").location() : o.location()) *
        (o.has("pose") ? readPose(o.at("pose")) : Eigen::Isometry3d::Identity());
    if (!o.has("primitives")) continue;
    const Field prims = o.at("primitives"), poses = o.at("primitive_poses");
    if (prims.size() != poses.size()) poses.fail(std::to_string(poses.size()) + " poses for " + std::to_string(prims.size()) + " primitives");
    for (std::size_t k = 0; k < prims.size(); ++k) {
      const Field p = prims.at(k);
      p.requireMap({"type", "dimensions"});
      Obstacle ob;
      ob.name = prims.size() == 1 ? id : id + "_" + std::to_string(k);
      ob.category = ObstacleCategory::Object;
      ob.weight = defaultWeight(ob.category);
      ob.shape = primitiveShape(p.at("type").asString(), p.at("dimensions").asDoubles(0), p.location());
      ob.root_T_obstacle = root_T_object * readPose(poses.at(k));
      out.obstacles.push_back(ob);
    }
  }
}

// MoveIt's text format, line by line.
void readTextScene(const std::string& path, MoveItProblem& out) {
  std::istringstream in(readInputFile(path, "the scene file"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  std::size_t at = 0;
  // `at` is the index of the next line, so the 1-based number of the line just read.
  auto fail = [&](const std::string& what) { throw InputError(path, static_cast<int>(std::min(at, lines.size())), "", what); };
  auto words = [&](std::size_t i) {
    std::istringstream s(i < lines.size() ? lines[i] : "");
    std::vector<std::string> w;
    for (std::string x; s >> x;) w.push_back(x);
    return w;
  };
  // The next line as `n` numbers; each word is read whole, so that "nan" and "inf" are numbers
  // (and refused as not finite), not the end of the line.
  auto numbers = [&](std::size_t n, const char* what) {
    if (at >= lines.size()) fail(std::string("the file ends where ") + what + " was expected");
    const std::vector<std::string> w = words(at);
    ++at;
    const std::string expected = std::string("expected ") + what + ": " + std::to_string(n) + " numbers";
    if (w.size() != n) fail(expected + ", got " + std::to_string(w.size()) + " words");
    std::vector<double> v;
    for (const std::string& x : w) {
      const char* first = x.data() + (x.size() > 1 && x[0] == '+' ? 1 : 0);  // from_chars takes no '+'
      double d = 0.0;
      const auto [end, ec] = std::from_chars(first, x.data() + x.size(), d);
      if (ec != std::errc() || end != x.data() + x.size()) fail(expected + ", got '" + x + "'");
      if (!std::isfinite(d)) fail(std::string(what) + " must be finite numbers, got '" + x + "'");
      v.push_back(d);
    }
    return v;
  };
  if (lines.empty()) throw InputError(path, 0, "", "the scene file is empty");
  out.scene_name = lines[at++];
  std::set<std::string> ids;
  while (at < lines.size()) {
    const std::string line = lines[at];
    if (line == ".") return;
    if (line.rfind("* ", 0) != 0) {
      ++at;
      fail("expected '* OBJECT' or '.', got '" + line + "'");
    }
    const std::string id = line.substr(2);
    ++at;
    if (!ids.insert(id).second) fail("duplicate object id '" + id + "'");
    // The newer format puts the object's pose (a position line, a quaternion line) before the
    // shape count: a line of three words there is a position.
    Eigen::Isometry3d root_T_object = Eigen::Isometry3d::Identity();
    if (words(at).size() == 3) {
      const auto p = numbers(3, "the object's position");
      const auto q = numbers(4, "the object's orientation (x y z w)");
      root_T_object = poseOf(Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Vector4d(q[0], q[1], q[2], q[3]),
                             InputLocation{path, static_cast<int>(at), ""});
    }
    // Each shape takes 5 lines: a count beyond what the rest of the file can hold is refused
    // before it becomes an int (found by fuzz_moveit: 7.8e9 overflowed the conversion).
    const auto count = numbers(1, "the number of shapes");
    const double most = static_cast<double>(lines.size() - std::min(at, lines.size())) / 5.0;
    if (!(count[0] >= 1 && count[0] == std::floor(count[0]))) fail("the number of shapes must be a whole number >= 1");
    if (count[0] > most) fail("object '" + id + "' has " + numberText(count[0]) + " shapes, more than the rest of the file holds");
    const int shapes = static_cast<int>(count[0]);
    for (int k = 0; k < shapes; ++k) {
      if (at >= lines.size()) fail("the file ends inside object '" + id + "'");
      const std::string type = lines[at++];
      const std::size_t dims = type == "box" ? 3 : type == "sphere" ? 1 : type == "cylinder" ? 2 : 0;
      if (dims == 0) fail("shape '" + type + "' of object '" + id + "' is not supported (box, sphere and cylinder are)");
      const auto d = numbers(dims, "the shape's dimensions");
      const InputLocation where{path, static_cast<int>(at), ""};
      const auto p = numbers(3, "the shape's position");
      const auto q = numbers(4, "the shape's orientation (x y z w)");
      numbers(4, "the shape's colour (r g b a)");
      Obstacle ob;
      ob.name = shapes == 1 ? id : id + "_" + std::to_string(k);
      ob.category = ObstacleCategory::Object;
      ob.weight = defaultWeight(ob.category);
      ob.shape = primitiveShape(type, d, where);
      ob.root_T_obstacle = root_T_object * poseOf(Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Vector4d(q[0], q[1], q[2], q[3]), where);
      out.obstacles.push_back(ob);
    }
  }
  at = lines.size();
  fail("the file ends without '.'");
}

std::string number(double x) {
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

MoveItProblem readMoveItScene(const std::string& path, const RobotModel& model) {
  MoveItProblem out;
  if (path.size() > 6 && path.compare(path.size() - 6, 6, ".scene") == 0) {
    readTextScene(path, out);  // no frames in the text format: every pose is the scene's
  } else {
    readYamlScene(path, model, out);
  }
  return out;
}

void readMoveItRequest(const std::string& path, const RobotModel& model, MoveItProblem& problem) {
  const Field root = yaml::loadFile(path);
  root.requireMap({"start_state", "goal_constraints", "group_name", "planner_id", "pipeline_id", "workspace_parameters",
                   "num_planning_attempts", "allowed_planning_time", "max_velocity_scaling_factor",
                   "max_acceleration_scaling_factor", "path_constraints", "trajectory_constraints", "reference_trajectories",
                   "cartesian_speed_end_effector_link", "max_cartesian_speed"});
  if (root.has("start_state")) readRobotState(root.at("start_state"), model, problem.state);
  if (root.has("group_name")) problem.group = root.at("group_name").asString();
  if (!root.has("goal_constraints")) root.fail("the request has no goal_constraints");
  const Field goals = root.at("goal_constraints");
  if (goals.size() == 0) goals.fail("the request has no goal constraint");
  const Field goal = goals.at(std::size_t{0});
  goal.requireMap({"name", "joint_constraints", "position_constraints", "orientation_constraints", "visibility_constraints"});
  for (const char* other : {"position_constraints", "orientation_constraints", "visibility_constraints"}) {
    if (goal.has(other) && goal.at(other).size() > 0) goal.at(other).fail("only joint constraints are supported as goals");
  }
  if (!goal.has("joint_constraints") || goal.at("joint_constraints").size() == 0) goal.fail("the goal has no joint constraint");
  const Field joints = goal.at("joint_constraints");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Field j = joints.at(i);
    j.requireMap({"joint_name", "position", "tolerance_above", "tolerance_below", "weight"});
    const std::string name = j.at("joint_name").asString();
    if (model.jointIndex(name) < 0) j.at("joint_name").fail("joint '" + name + "' is not a movable joint of " + model.source());
    problem.goal[name] = j.at("position").asDouble();
  }
}

std::vector<std::string> baxterGroupTips(const std::string& group) {
  if (group == "both_arms") return {"right_gripper", "left_gripper"};
  if (group == "right_arm") return {"right_gripper"};
  if (group == "left_arm") return {"left_gripper"};
  return {};
}

std::string scenarioYaml(const MoveItProblem& problem, const RobotModel& model, const std::string& urdf,
                         const std::string& base, const std::vector<std::string>& tips) {
  const JointGroup group(model, base, tips);
  auto value = [&](const std::map<std::string, double>& m, const std::string& joint) {
    const auto it = m.find(joint);
    return it == m.end() ? 0.0 : it->second;
  };
  for (const auto& [joint, q] : problem.goal) {
    if (group.indexOf(joint) < 0) {
      throw std::invalid_argument("joint '" + joint + "' has a goal but the group does not move it");
    }
  }
  std::ostringstream y;
  y << "# Imported by `safeplan import` from a MoveIt problem" << (problem.scene_name.empty() ? "" : " (" + problem.scene_name + ")")
    << ".\n# Root frame " << model.rootLink() << "; metres, radians.\n";
  y << "robot:\n  urdf: " << quoted(urdf) << "\n  base: " << quoted(base) << "\n  tips: [";
  for (std::size_t i = 0; i < tips.size(); ++i) y << (i ? ", " : "") << quoted(tips[i]);
  y << "]\nstart:\n";
  for (const Joint& j : model.joints()) y << "  " << quoted(j.name) << ": " << number(value(problem.state, j.name)) << "\n";
  y << "goal:\n  joints:\n";
  for (const std::string& j : group.jointNames()) {
    y << "    " << quoted(j) << ": " << number(problem.goal.count(j) ? problem.goal.at(j) : value(problem.state, j)) << "\n";
  }
  y << "obstacles:" << (problem.obstacles.empty() ? " []\n" : "\n");
  for (const Obstacle& o : problem.obstacles) {
    y << "  - {name: " << quoted(o.name) << ", category: object, shape: " << shapeTypeName(o.shape.type);
    switch (o.shape.type) {
      case ShapeType::Box:
        y << ", size: [" << number(o.shape.size.x()) << ", " << number(o.shape.size.y()) << ", " << number(o.shape.size.z()) << "]";
        break;
      case ShapeType::Sphere: y << ", radius: " << number(o.shape.radius); break;
      case ShapeType::Cylinder:
      case ShapeType::Capsule: y << ", radius: " << number(o.shape.radius) << ", length: " << number(o.shape.length); break;
      case ShapeType::Convex: throw std::logic_error("writeScenarioFile: a MoveIt import has no convex obstacles");
    }
    const Eigen::Vector3d p = o.root_T_obstacle.translation();
    const Eigen::Quaterniond q(o.root_T_obstacle.linear());
    y << ",\n     position: [" << number(p.x()) << ", " << number(p.y()) << ", " << number(p.z()) << "], quaternion: ["
      << number(q.x()) << ", " << number(q.y()) << ", " << number(q.z()) << ", " << number(q.w()) << "]}\n";
  }
  // A MoveIt problem's goal is typically a grasp, with the fingers 1-2 cm from the object
  // (MotionBenchMaker's): the exact model decides contact, not the spheres' tolerance.
  y << "planner: {exact_below: " << number(kImportedExactBelow) << "}\n";
  return y.str();
}

}  // namespace safeplan
