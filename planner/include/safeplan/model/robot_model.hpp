#pragma once
// A robot read from URDF (urdfdom): the kinematic tree flattened in topological order,
// with joint limits, inertials and the collision primitives of every link.
// Frames: every link pose is the pose of the link frame in the URDF root frame.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/geometry/shapes.hpp"

namespace safeplan {

enum class JointType { Fixed, Revolute, Continuous, Prismatic };

struct JointLimits {
  double lower = 0.0;     ///< [rad] or [m]
  double upper = 0.0;     ///< [rad] or [m]
  double velocity = 0.0;  ///< [rad/s] or [m/s]; 0 when the URDF gives none
  double effort = 0.0;    ///< [N m] or [N]
};

/// A movable joint (fixed joints are folded into their child link's origin).
struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  int child_link = -1;  ///< index into RobotModel::links()
  JointLimits limits;   ///< continuous joints: lower = -inf, upper = +inf
  double damping = 0.0;
};

struct CollisionPrimitive {
  std::string name;                                           ///< URDF collision name, may be empty
  Shape shape;                                                ///< in its own frame (shapes.hpp)
  Eigen::Isometry3d link_T_shape = Eigen::Isometry3d::Identity();  ///< shape frame in link frame
};

struct Inertial {
  double mass = 0.0;                                                 ///< [kg]
  Eigen::Isometry3d link_T_com = Eigen::Isometry3d::Identity();      ///< inertial frame in link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();                 ///< [kg m^2], inertial frame
};

struct Link {
  std::string name;
  int parent = -1;                  ///< parent link index, -1 for the root
  std::string joint_name;           ///< joint from the parent (empty for the root)
  JointType joint_type = JointType::Fixed;
  Eigen::Isometry3d parent_T_joint = Eigen::Isometry3d::Identity();  ///< joint origin in parent frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit joint axis in the joint frame
  int joint = -1;                   ///< index into RobotModel::joints(), -1 if fixed
  std::vector<CollisionPrimitive> collisions;
  Inertial inertial;
};

class RobotModel {
 public:
  /// Reads a URDF file. Collision meshes are convex pieces in STL files (mesh_shape.hpp says
  /// how their names are resolved). Throws InputError naming the file (and the line or
  /// element) for malformed XML, an invalid model, or a mesh that cannot be read or is not
  /// convex.
  static RobotModel fromUrdfFile(const std::string& path);
  /// Same from text; `source_name` is used in error messages and, when it is a file's path,
  /// to resolve relative mesh names.
  static RobotModel fromUrdfString(const std::string& xml, const std::string& source_name);

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::string& rootLink() const { return links_.front().name; }
  /// Links in topological order (a parent always precedes its children); root first.
  const std::vector<Link>& links() const { return links_; }
  /// Movable joints in topological order of their child links.
  const std::vector<Joint>& joints() const { return joints_; }
  /// -1 when absent.
  int linkIndex(const std::string& name) const;
  int jointIndex(const std::string& name) const;

  /// Pose of the child frame of link `link` relative to its parent frame at joint value q
  /// (q ignored for fixed joints). No allocation.
  Eigen::Isometry3d parentTLink(int link, double q) const;

  /// Poses of all links in the root frame; `joint_values` has one entry per joints()
  /// element. `root_T_link` is resized once to links().size().
  void computeLinkPoses(const Eigen::Ref<const Eigen::VectorXd>& joint_values,
                        std::vector<Eigen::Isometry3d>& root_T_link) const;

 private:
  std::string name_;
  std::string source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
};

}  // namespace safeplan
