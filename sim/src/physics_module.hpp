#pragma once
// The interface between safeplan_sim and its Bullet physics module (issue 11).
//
// A `safeplan plan` process must reach planning within 30 ms of exec (issue 11's startup
// target); mapping and relocating libBulletDynamics, libBulletCollision and libLinearMath
// cost about 3 ms of it, in every process that links safeplan_sim, for a physics world that
// planning never makes. So, as the OpenGL code (render_module.hpp), every Bullet call lives in
// a module of its own (libsafeplan_physics_bullet.so, a CMake MODULE library) that the first
// PhysicsWorld loads with dlopen() (loadPhysicsModule()), and nothing else links Bullet.
//
// The boundary is C and plain data only, so that the module needs nothing of the project's
// libraries (its own copy of them would be a second, diverging state). PhysicsWorld::Impl
// (physics_world.cpp) keeps everything the project knows: which links merge into a body, their
// mass properties and principal frames, which joints move, the people's postures, the
// obstacles, what a contact is named. It hands the module a world already worked out in
// doubles (SafeplanPhysicsWorldDesc); the module converts each number to Bullet's float
// exactly where the world used to and makes the same Bullet calls in the same order, so that
// a simulation is bit for bit what it was when the world called Bullet itself.
// kPhysicsModuleVersion changes with any change of these structs or of their meaning.
#include <cstddef>
#include <cstdint>

inline constexpr std::uint32_t kPhysicsModuleVersion = 2;  // 2: convex hulls (issue 12)
/// The one symbol the module exports: `const SafeplanPhysicsModule* safeplan_physics_module()`.
inline constexpr const char* kPhysicsModuleEntry = "safeplan_physics_module";

extern "C" {

enum SafeplanPhysicsShapeType : std::int32_t {
  kSafeplanPhysicsBox = 0,       ///< size = full edge lengths
  kSafeplanPhysicsSphere = 1,    ///< radius
  kSafeplanPhysicsCylinder = 2,  ///< radius, length along z, centred
  kSafeplanPhysicsCapsule = 3,   ///< radius, length along z without the caps, centred
  kSafeplanPhysicsConvex = 4,    ///< the convex hull of `vertices` (issue 12: URDF collision meshes)
};

/// A convex primitive. Boxes and cylinders get the world's shape_margin (Bullet rounds their
/// edges by it); spheres and capsules are exact. A convex hull is shrunk by the margin (each
/// face moved inwards by it) before Bullet's margin is put around it, so that its faces stay
/// where the polytope's are and only its edges and corners are rounded, as a box's: Bullet's
/// margin would otherwise inflate the hull by that much on every side. (A hull thinner than
/// the margin is shrunk by less, and its margin is what it was shrunk by.)
struct SafeplanPhysicsShape {
  std::int32_t type;
  double size[3];
  double radius;
  double length;
  const double* vertices;    ///< convex only: x, y, z of each point, local frame; read during create() only
  std::size_t vertex_count;  ///< convex only: points in `vertices`, at least 4 spanning a volume
};

/// A rigid transform: rotation (row-major 3x3) and translation. Going in, any proper
/// rotation; coming out, Bullet's float values as they are (not re-orthonormalised).
struct SafeplanPhysicsPose {
  double rotation[9];
  double translation[3];
};

/// Collision filter of a kind of object: its group bits and the groups it meets.
struct SafeplanPhysicsFilter {
  std::int32_t group;
  std::int32_t mask;
};

enum SafeplanPhysicsJointType : std::int32_t {
  kSafeplanPhysicsRevolute = 0,
  kSafeplanPhysicsPrismatic = 1,
};

/// A link of the robot's multibody (Bullet link i is body i + 1; body 0 is the fixed base),
/// everything in the frames btMultiBody::setupRevolute()/setupPrismatic() take.
struct SafeplanPhysicsLink {
  double mass;                   ///< [kg]
  double inertia[3];             ///< principal moments [kg m^2], about the COM
  std::int32_t parent;           ///< Bullet link index of the parent, -1 for the base
  std::int32_t joint_type;       ///< SafeplanPhysicsJointType
  double parent_to_this[4];      ///< rotation from the parent's COM frame to this one: x, y, z, w
  double joint_axis[3];          ///< in this link's COM frame
  double parent_com_to_joint[3]; ///< the joint's pivot in the parent's COM frame
  double joint_to_com[3];        ///< the pivot to this link's COM, in this link's COM frame
  double motor_max_impulse;      ///< [N s] or [N m s] per step of the joint's motor
};

/// One collision primitive of the robot: a child of its body's compound shape.
struct SafeplanPhysicsRobotPrimitive {
  std::int32_t body;             ///< 0 = base, b = Bullet link b - 1
  SafeplanPhysicsShape shape;
  SafeplanPhysicsPose body_T_shape;  ///< in the body's COM frame
};

/// A static or kinematic object: one shape at a pose.
struct SafeplanPhysicsObject {
  SafeplanPhysicsShape shape;
  SafeplanPhysicsPose root_T_object;
};

/// A dynamic body of two children (0: the balloon's sphere, 1: its rod) hinged to the world.
struct SafeplanPhysicsBalloon {
  SafeplanPhysicsPose root_T_body;
  SafeplanPhysicsShape ball, rod;
  SafeplanPhysicsPose body_T_ball, body_T_rod;
  double mass;           ///< [kg]
  double inertia;        ///< [kg m^2], the same about every axis
  double hinge_pivot[3]; ///< the point-to-point constraint's pivot, in the body frame
};

/// The whole world, in the order the module adds it: the robot (multibody, then its
/// colliders, then its motors), the static objects, the balloons, the kinematic objects, the
/// floor. Arrays are read during create() only.
struct SafeplanPhysicsWorldDesc {
  double gravity;        ///< [m/s^2], along -z
  double shape_margin;   ///< [m] of boxes and cylinders
  double base_mass;      ///< [kg] of the fixed base (its mass does not matter, must be > 0)
  const SafeplanPhysicsLink* links;
  std::size_t link_count;
  const SafeplanPhysicsRobotPrimitive* robot_primitives;  ///< each body's children in order
  std::size_t robot_primitive_count;
  const SafeplanPhysicsObject* statics;
  std::size_t static_count;
  const SafeplanPhysicsBalloon* balloons;
  std::size_t balloon_count;
  const SafeplanPhysicsObject* kinematics;
  std::size_t kinematic_count;
  double floor_z;        ///< the floor: the plane z = floor_z
  double robot_friction, static_friction, balloon_friction, floor_friction;
  SafeplanPhysicsFilter robot_base, robot_links, static_filter, balloon_filter, kinematic_filter, floor_filter;
};

/// What the module reports after every reset and step: joint state and body poses. All
/// arrays are the caller's, sized from the description.
struct SafeplanPhysicsReadout {
  double* joint_positions;              ///< [link_count], [rad] or [m]
  double* joint_velocities;             ///< [link_count]
  SafeplanPhysicsPose* body_poses;      ///< [link_count + 1], the base first
  SafeplanPhysicsPose* balloon_poses;   ///< [balloon_count]
  double* balloon_angular_velocities;   ///< [3 * balloon_count], [rad/s]
};

/// A kinematic object's new pose: Bullet moves it there during the next step (and derives
/// its velocity from the move).
struct SafeplanPhysicsKinematicMove {
  std::size_t object;  ///< SafeplanPhysicsWorldDesc::kinematics index
  SafeplanPhysicsPose root_T_object;
};

/// One physics step's inputs, applied in this order: kinematic moves; per link, its motor's
/// position then velocity target and its joint torque; per balloon, its torque.
struct SafeplanPhysicsStepInput {
  const SafeplanPhysicsKinematicMove* moves;
  std::size_t move_count;
  const double* target_positions;   ///< [link_count]
  const double* target_velocities;  ///< [link_count]
  double position_gain, velocity_gain;
  const double* joint_torques;      ///< [link_count]
  const double* balloon_torques;    ///< [3 * balloon_count], world frame
  double time_step;                 ///< [s]
};

/// What a collision object is, in contacts and shape references.
enum SafeplanPhysicsKind : std::int32_t {
  kSafeplanPhysicsStatic = 1,       ///< index: SafeplanPhysicsWorldDesc::statics
  kSafeplanPhysicsBalloonBody = 2,  ///< index: balloons; child 0 the sphere, 1 the rod
  kSafeplanPhysicsFloor = 3,
  kSafeplanPhysicsKinematic = 4,    ///< index: kinematics
};

/// One point of a contact manifold between a robot collider and another object, as Bullet
/// left it after the step (speculative points included).
struct SafeplanPhysicsContactPoint {
  std::int32_t body;         ///< the robot's body (0 = base)
  std::int32_t child;        ///< the compound child of that body Bullet reported (may be -1)
  std::int32_t other_kind;   ///< SafeplanPhysicsKind
  std::int32_t other_index;
  std::int32_t other_child;
  double distance;           ///< [m], negative when penetrating
  double applied_impulse;    ///< [N s] of the solver's normal impulse
};

/// A shape of an object other than the robot's: kind, index and child as in contacts.
struct SafeplanPhysicsShapeRef {
  std::int32_t kind;
  std::int32_t index;
  std::int32_t child;
};

/// The module's functions. Errors are written to `error` (NUL-terminated, at most
/// `error_size` bytes).
struct SafeplanPhysicsModule {
  std::uint32_t version;  ///< kPhysicsModuleVersion of the module's build
  /// The world of `desc`, or null with the reason in `error`.
  void* (*create)(const SafeplanPhysicsWorldDesc* desc, char* error, std::size_t error_size);
  void (*destroy)(void* world);
  /// Puts every joint at `positions` ([link_count]) at rest, then fills `out`.
  void (*reset_joints)(void* world, const double* positions, SafeplanPhysicsReadout* out);
  /// One step (SafeplanPhysicsStepInput says in what order), then fills `out` and keeps the
  /// robot's contact points for contacts().
  void (*step)(void* world, const SafeplanPhysicsStepInput* in, SafeplanPhysicsReadout* out);
  /// The robot's contact points of the last step; `*points` is valid until the next step.
  std::size_t (*contacts)(const void* world, const SafeplanPhysicsContactPoint** points);
  /// Signed distance between robot primitive `robot_primitive` at `root_T_primitive` and
  /// `other` at `root_T_other`, by btGjkEpaSolver2: GJK on the shapes' cores, less both
  /// margins; EPA's (negative) depth when the cores overlap. False when neither converged.
  /// A convex hull's core is the hull shrunk by its margin, so for it too this is the
  /// distance to the shape itself (its edges and corners rounded by the margin).
  bool (*closest_distance)(const void* world, std::size_t robot_primitive, const SafeplanPhysicsPose* root_T_primitive,
                           SafeplanPhysicsShapeRef other, const SafeplanPhysicsPose* root_T_other, double* distance);
};

}  // extern "C"

namespace safeplan::sim {

/// The physics module, loaded on the first call and kept for the life of the process (never
/// unloaded). Looked for, in this order, at $SAFEPLAN_PHYSICS_MODULE when it is set (and
/// nowhere else then), next to the running executable, and where the build put it
/// (SAFEPLAN_PHYSICS_MODULE_PATH). Throws std::runtime_error naming every place tried and
/// why it failed.
const SafeplanPhysicsModule& loadPhysicsModule();

}  // namespace safeplan::sim
