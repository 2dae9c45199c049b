#include "safeplan/sim/physics_world.hpp"

#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "physics_module.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/humans/awareness.hpp"
#include "safeplan/humans/human_model.hpp"

// The project's side of the Bullet world. Bullet itself is behind the physics module
// (physics_module.hpp: libsafeplan_physics_bullet.so, loaded when the first world is made) so
// that processes which never simulate, above all `safeplan plan` with its 30 ms startup target
// (issue 11), do not load it. Everything the project knows stays here, in doubles; the module
// gets plain structs and does the float conversions and Bullet calls the world used to make
// itself, in the same order, so that results are bit for bit the same.

namespace safeplan::sim {
namespace {

SafeplanPhysicsPose toPose(const Eigen::Isometry3d& t) {
  SafeplanPhysicsPose p{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) p.rotation[3 * i + j] = t.linear()(i, j);
    p.translation[i] = t.translation()[i];
  }
  return p;
}
Eigen::Isometry3d toEigen(const SafeplanPhysicsPose& p) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = p.rotation[3 * i + j];
  }
  // Bullet's float rotations drift from orthonormal by ~1e-7; re-orthonormalize so poses stay proper.
  const Eigen::Quaterniond q(out.linear());
  out.linear() = q.normalized().toRotationMatrix();
  out.translation() = Eigen::Vector3d(p.translation[0], p.translation[1], p.translation[2]);
  return out;
}
void copy3(double out[3], const Eigen::Vector3d& v) { out[0] = v.x(), out[1] = v.y(), out[2] = v.z(); }
// A shape for the module. A convex polytope's vertices go as x, y, z triples into `store`,
// which must outlive the module's create() (it reads them there only); a deque, so that
// earlier shapes' pointers stay valid as it grows.
SafeplanPhysicsShape toShape(const Shape& s, std::deque<std::vector<double>>& store) {
  SafeplanPhysicsShape out{};
  switch (s.type) {
    case ShapeType::Box: out.type = kSafeplanPhysicsBox; break;
    case ShapeType::Sphere: out.type = kSafeplanPhysicsSphere; break;
    case ShapeType::Cylinder: out.type = kSafeplanPhysicsCylinder; break;
    case ShapeType::Capsule: out.type = kSafeplanPhysicsCapsule; break;
    case ShapeType::Convex: {
      out.type = kSafeplanPhysicsConvex;
      std::vector<double>& xyz = store.emplace_back();
      for (const Eigen::Vector3d& v : s.polytope->vertices()) xyz.insert(xyz.end(), {v.x(), v.y(), v.z()});
      out.vertices = xyz.data();
      out.vertex_count = s.polytope->vertices().size();
      break;
    }
  }
  copy3(out.size, s.size);
  out.radius = s.radius;
  out.length = s.length;
  return out;
}

// Collision filter groups: who touches whom.
constexpr int kRobot = 1 << 6, kObject = 1 << 7, kBalloon = 1 << 8, kHuman = 1 << 9, kFloor = 1 << 10;
constexpr int kRobotMask = kObject | kBalloon | kHuman | kFloor;
constexpr int kObjectMask = kRobot | kBalloon;
constexpr int kBalloonMask = kRobot | kObject | kBalloon | kHuman;  // not the floor: the hinge holds the rod there
constexpr int kHumanMask = kRobot | kBalloon;
constexpr int kFloorMask = kRobot;
// Friction coefficients (Bullet's combined friction is the product of both bodies').
constexpr double kRobotFriction = 0.5, kObjectFriction = 0.5, kBalloonFriction = 0.5, kFloorFriction = 0.8;

// Mass properties of several links merged into one body, in the body's URDF link frame.
struct MassProperties {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com, body link axes
};

// The principal frame of an inertia: body frame B (rotation + com) and the diagonal.
void principalFrame(const MassProperties& mp, Eigen::Isometry3d& link_T_body, Eigen::Vector3d& diagonal) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mp.inertia);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) *= -1.0;  // a proper rotation
  link_T_body = Eigen::Isometry3d::Identity();
  link_T_body.linear() = axes;
  link_T_body.translation() = mp.com;
  // Bullet needs positive principal moments; the URDF's frame-only links carry 1e-8.
  diagonal = eig.eigenvalues().cwiseMax(1e-8);
}

}  // namespace

struct PhysicsWorld::Impl {
  const Scenario& scenario;
  PhysicsOptions options;
  double h = 0.001;
  double time = 0.0;
  long long steps = 0;  // time = steps * h, without accumulating rounding

  const SafeplanPhysicsModule& bullet;
  void* world = nullptr;  // the module's

  // The world as the module is given it (build()), kept for the sizes and the names.
  std::vector<SafeplanPhysicsLink> desc_links;
  std::vector<SafeplanPhysicsRobotPrimitive> desc_primitives;
  std::vector<SafeplanPhysicsObject> desc_statics, desc_kinematics;
  std::vector<SafeplanPhysicsBalloon> desc_balloons;
  std::deque<std::vector<double>> desc_vertices;  // convex shapes' points (toShape())
  double base_mass = 1.0;

  // Robot.
  std::vector<int> body_of_link;                  // URDF link -> body (0 = base, b = Bullet link b-1)
  std::vector<Eigen::Isometry3d> body_T_link;     // URDF link frame in its body's (COM) frame
  std::vector<int> model_joint_of_body;           // body -> RobotModel joint index (-1 for base)
  std::vector<int> body_of_model_joint;           // RobotModel joint -> body
  std::vector<double> damping_of_body;            // URDF joint damping [N m s/rad]
  std::vector<std::vector<std::pair<int, int>>> compound_children;  // per body: (link, primitive)
  struct Primitive {
    std::size_t index;  // the module's robot primitive
    Eigen::Isometry3d link_T_shape;
  };
  std::vector<std::vector<Primitive>> link_primitives;  // per URDF link
  std::vector<double> target_q, target_qd;              // per body (index 0 unused)
  std::vector<Eigen::Isometry3d> link_poses;
  std::vector<Eigen::Isometry3d> body_pose;

  // What the module reports after every reset and step (SafeplanPhysicsReadout), and the
  // step's inputs: kept to avoid allocating every physics step.
  std::vector<double> joint_q, joint_qd;           // per Bullet link
  std::vector<SafeplanPhysicsPose> body_raw;       // per body
  std::vector<SafeplanPhysicsPose> balloon_raw;    // per balloon
  std::vector<double> balloon_w;                   // 3 per balloon
  std::vector<SafeplanPhysicsKinematicMove> moves;
  std::vector<double> in_q, in_qd, in_torque;      // per Bullet link
  std::vector<double> in_balloon_torque;           // 3 per balloon

  // Obstacles (allObstacles order) and how to find their shape and pose in the module.
  struct ObstacleSlot {
    SafeplanPhysicsShapeRef ref{kSafeplanPhysicsStatic, -1, 0};
    Eigen::Isometry3d object_T_obstacle = Eigen::Isometry3d::Identity();  // in its balloon's body frame
  };
  std::vector<Obstacle> obstacles;
  std::vector<ObstacleSlot> slots;
  std::vector<std::size_t> obstacle_of_static, obstacle_of_kinematic;  // module index -> obstacles index
  std::vector<humans::HumanModel> people;
  std::vector<std::size_t> first_part;       // per person: obstacles index of their first part
  std::vector<Eigen::Vector3d> balloon_rest;
  std::vector<Contact> contacts;

  // The first world of the process loads the module (physics_module.hpp).
  Impl(const Scenario& sc, PhysicsOptions opt) : scenario(sc), options(opt), bullet(loadPhysicsModule()) {}
  ~Impl() {
    if (world) bullet.destroy(world);
  }

  void describeRobot();
  void describeObstacles();
  void build();
  SafeplanPhysicsReadout readout();
  void updatePeople(double t);
  void updateLinkPoses();
  void collectContacts();
  std::string otherName(int kind, int index, int child) const;
};

void PhysicsWorld::Impl::describeRobot() {
  const RobotModel& model = *scenario.scene.robot;
  const auto& links = model.links();
  const std::size_t n = links.size();
  // Bodies: the root and every link behind a movable joint; fixed links join their parent's.
  std::vector<int> owner(n, 0);
  std::vector<Eigen::Isometry3d> owner_T_link(n, Eigen::Isometry3d::Identity());  // in the owner's URDF link frame
  std::vector<int> body_link = {0};
  // Joints outside the group (Baxter's other arm, the head pan) stay at the reference: no plan
  // moves them, so they are fixed at it, which keeps the multibody to the group's joints (half
  // the links and motors, and a solver that works on the joints that matter).
  const JointGroup& group = *scenario.scene.group;
  Eigen::VectorXd reference = scenario.reference;
  if (reference.size() == 0) reference = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints().size()));
  for (std::size_t l = 1; l < n; ++l) {
    const Link& link = links[l];
    const auto p = static_cast<std::size_t>(link.parent);
    const bool moves = link.joint_type != JointType::Fixed && group.indexOf(link.joint_name) >= 0;
    if (!moves) {
      owner[l] = owner[p];
      const double q = link.joint >= 0 ? reference[link.joint] : 0.0;
      owner_T_link[l] = owner_T_link[p] * model.parentTLink(static_cast<int>(l), q);
    } else {
      owner[l] = static_cast<int>(body_link.size());
      body_link.push_back(static_cast<int>(l));
    }
  }
  const std::size_t bodies_n = body_link.size();
  std::vector<MassProperties> mass(bodies_n);
  for (std::size_t l = 0; l < n; ++l) {
    const Inertial& in = links[l].inertial;
    if (in.mass <= 0.0) continue;
    MassProperties& mp = mass[static_cast<std::size_t>(owner[l])];
    const Eigen::Isometry3d owner_T_com = owner_T_link[l] * in.link_T_com;
    const Eigen::Vector3d c = owner_T_com.translation();
    const Eigen::Matrix3d r = owner_T_com.linear();
    // Combine: new com, then every part's inertia moved to it (parallel-axis theorem).
    const double m_total = mp.mass + in.mass;
    const Eigen::Vector3d new_com = (mp.mass * mp.com + in.mass * c) / m_total;
    const auto shift = [](double m, const Eigen::Vector3d& d) {
      return Eigen::Matrix3d(m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
    };
    mp.inertia = mp.inertia + shift(mp.mass, mp.com - new_com) + r * in.inertia * r.transpose() + shift(in.mass, c - new_com);
    mp.mass = m_total;
    mp.com = new_com;
  }

  std::vector<Eigen::Isometry3d> link_T_body(bodies_n, Eigen::Isometry3d::Identity());  // COM frame in its URDF link frame
  std::vector<Eigen::Vector3d> diagonal(bodies_n, Eigen::Vector3d::Ones());
  for (std::size_t b = 1; b < bodies_n; ++b) principalFrame(mass[b], link_T_body[b], diagonal[b]);
  // The fixed base: its frame is the root frame itself (a fixed base's mass does not matter).
  base_mass = std::max(mass[0].mass, 1.0);

  model_joint_of_body.assign(bodies_n, -1);
  body_of_model_joint.assign(model.joints().size(), -1);
  damping_of_body.assign(bodies_n, 0.0);
  desc_links.assign(bodies_n - 1, SafeplanPhysicsLink{});
  for (std::size_t b = 1; b < bodies_n; ++b) {
    const auto l = static_cast<std::size_t>(body_link[b]);
    const Link& link = links[l];
    const auto p = static_cast<std::size_t>(link.parent);
    const auto pb = static_cast<std::size_t>(owner[p]);
    // The joint frame in the parent body's COM frame, and this body's COM frame in the joint
    // frame (= this link's frame at q = 0).
    const Eigen::Isometry3d parent_T_joint = link_T_body[pb].inverse() * owner_T_link[p] * link.parent_T_joint;
    const Eigen::Isometry3d& joint_T_body = link_T_body[b];
    const Eigen::Matrix3d this_R_parent = joint_T_body.linear().transpose() * parent_T_joint.linear().transpose();
    const Eigen::Vector3d axis = joint_T_body.linear().transpose() * link.axis;
    const Eigen::Vector3d pivot_to_com = joint_T_body.linear().transpose() * joint_T_body.translation();
    SafeplanPhysicsLink& d = desc_links[b - 1];
    d.mass = mass[b].mass;
    copy3(d.inertia, diagonal[b]);
    d.parent = static_cast<int>(pb) - 1;
    d.joint_type = link.joint_type == JointType::Prismatic ? kSafeplanPhysicsPrismatic : kSafeplanPhysicsRevolute;
    Eigen::Quaterniond q(this_R_parent);
    q.normalize();
    d.parent_to_this[0] = q.x(), d.parent_to_this[1] = q.y(), d.parent_to_this[2] = q.z(), d.parent_to_this[3] = q.w();
    copy3(d.joint_axis, axis);
    copy3(d.parent_com_to_joint, Eigen::Vector3d(parent_T_joint.translation()));
    copy3(d.joint_to_com, pivot_to_com);
    // The joint's motor: the impulse per step bounded by the URDF effort.
    const double effort = model.joints()[static_cast<std::size_t>(link.joint)].limits.effort;
    d.motor_max_impulse = (effort > 0 ? effort : 1e4) * h;
    model_joint_of_body[b] = link.joint;
    body_of_model_joint[static_cast<std::size_t>(link.joint)] = static_cast<int>(b);
    damping_of_body[b] = model.joints()[static_cast<std::size_t>(link.joint)].damping;
  }

  // Colliders: every primitive of the body's links in one compound, in the body's COM frame.
  body_of_link = owner;
  body_T_link.resize(n);
  link_primitives.assign(n, {});
  compound_children.assign(bodies_n, {});
  for (std::size_t l = 0; l < n; ++l) {
    const auto b = static_cast<std::size_t>(owner[l]);
    body_T_link[l] = link_T_body[b].inverse() * owner_T_link[l];
    for (std::size_t k = 0; k < links[l].collisions.size(); ++k) {
      const CollisionPrimitive& prim = links[l].collisions[k];
      link_primitives[l].push_back({desc_primitives.size(), prim.link_T_shape});
      desc_primitives.push_back({static_cast<int>(b), toShape(prim.shape, desc_vertices), toPose(body_T_link[l] * prim.link_T_shape)});
      compound_children[b].push_back({static_cast<int>(l), static_cast<int>(k)});
    }
  }
}

void PhysicsWorld::Impl::describeObstacles() {
  obstacles = scenario.allObstacles();
  slots.resize(obstacles.size());
  const auto& objects = scenario.scene.obstacles;
  std::vector<int> balloon_of(objects.size(), -1);  // object -> balloon spec using it
  for (std::size_t i = 0; i < scenario.simulation.balloons.size(); ++i) {
    balloon_of[scenario.simulation.balloons[i].balloon] = static_cast<int>(i);
    balloon_of[scenario.simulation.balloons[i].rod] = static_cast<int>(i);
  }
  // Static objects.
  for (std::size_t o = 0; o < objects.size(); ++o) {
    if (balloon_of[o] >= 0) continue;
    slots[o].ref = {kSafeplanPhysicsStatic, static_cast<int>(desc_statics.size()), 0};
    obstacle_of_static.push_back(o);
    desc_statics.push_back({toShape(objects[o].shape, desc_vertices), toPose(objects[o].root_T_obstacle)});
  }
  // Balloons: sphere and rod in one body whose frame is at the balloon's centre (the rod's
  // mass is neglected: all of `mass` is the balloon's, a thin shell, I = 2/3 m r^2).
  for (std::size_t i = 0; i < scenario.simulation.balloons.size(); ++i) {
    const BalloonSpec& spec = scenario.simulation.balloons[i];
    const Obstacle& ball = objects[spec.balloon];
    const Obstacle& rod = objects[spec.rod];
    Eigen::Isometry3d root_T_body = Eigen::Isometry3d::Identity();
    root_T_body.translation() = ball.root_T_obstacle.translation();
    const Eigen::Isometry3d body_T_ball = root_T_body.inverse() * ball.root_T_obstacle;
    const Eigen::Isometry3d body_T_rod = root_T_body.inverse() * rod.root_T_obstacle;
    SafeplanPhysicsBalloon d{};
    d.root_T_body = toPose(root_T_body);
    d.ball = toShape(ball.shape, desc_vertices);
    d.rod = toShape(rod.shape, desc_vertices);
    d.body_T_ball = toPose(body_T_ball);
    d.body_T_rod = toPose(body_T_rod);
    d.mass = spec.mass;
    d.inertia = 2.0 / 3.0 * spec.mass * ball.shape.radius * ball.shape.radius;
    // The hinge: the rod's anchor (its end away from the balloon: on the floor, or on the
    // ceiling for a hung balloon) stays where it is.
    copy3(d.hinge_pivot, Eigen::Vector3d(root_T_body.inverse() * rodEnds(rod, ball).root_p_anchor));
    desc_balloons.push_back(d);
    slots[spec.balloon] = {{kSafeplanPhysicsBalloonBody, static_cast<int>(i), 0}, body_T_ball};  // compound child 0
    slots[spec.rod] = {{kSafeplanPhysicsBalloonBody, static_cast<int>(i), 1}, body_T_rod};
    balloon_rest.push_back(root_T_body.translation());
  }
  // People: one kinematic body per part.
  for (const ScenarioHuman& h : scenario.humans) people.push_back(h.model);
  std::size_t index = objects.size();
  for (const auto& person : people) {
    first_part.push_back(index);
    for (const Obstacle& part : person.parts()) {
      slots[index].ref = {kSafeplanPhysicsKinematic, static_cast<int>(desc_kinematics.size()), 0};
      obstacle_of_kinematic.push_back(index);
      desc_kinematics.push_back({toShape(part.shape, desc_vertices), toPose(part.root_T_obstacle)});
      ++index;
    }
  }
}

void PhysicsWorld::Impl::build() {
  describeRobot();
  describeObstacles();
  SafeplanPhysicsWorldDesc d{};
  d.gravity = options.gravity;
  d.shape_margin = options.shape_margin;
  d.base_mass = base_mass;
  d.links = desc_links.data();
  d.link_count = desc_links.size();
  d.robot_primitives = desc_primitives.data();
  d.robot_primitive_count = desc_primitives.size();
  d.statics = desc_statics.data();
  d.static_count = desc_statics.size();
  d.balloons = desc_balloons.data();
  d.balloon_count = desc_balloons.size();
  d.kinematics = desc_kinematics.data();
  d.kinematic_count = desc_kinematics.size();
  d.floor_z = scenario.floor_z;
  d.robot_friction = kRobotFriction;
  d.static_friction = kObjectFriction;
  d.balloon_friction = kBalloonFriction;
  d.floor_friction = kFloorFriction;
  d.robot_base = {kRobot, kBalloon | kHuman};  // the fixed base only meets what moves
  d.robot_links = {kRobot, kRobotMask};
  d.static_filter = {kObject, kObjectMask};
  d.balloon_filter = {kBalloon, kBalloonMask};
  d.kinematic_filter = {kHuman, kHumanMask};
  d.floor_filter = {kFloor, kFloorMask};
  char error[512] = "";
  world = bullet.create(&d, error, sizeof error);
  if (!world) throw std::runtime_error(std::string("Bullet world: ") + error);

  const std::size_t links_n = desc_links.size();
  joint_q.assign(links_n, 0.0);
  joint_qd.assign(links_n, 0.0);
  body_raw.assign(links_n + 1, SafeplanPhysicsPose{});
  balloon_raw.assign(desc_balloons.size(), SafeplanPhysicsPose{});
  balloon_w.assign(3 * desc_balloons.size(), 0.0);
  in_q.assign(links_n, 0.0);
  in_qd.assign(links_n, 0.0);
  in_torque.assign(links_n, 0.0);
  in_balloon_torque.assign(3 * desc_balloons.size(), 0.0);
  target_q.assign(links_n + 1, 0.0);
  target_qd.assign(links_n + 1, 0.0);
}

SafeplanPhysicsReadout PhysicsWorld::Impl::readout() {
  return {joint_q.data(), joint_qd.data(), body_raw.data(), balloon_raw.data(), balloon_w.data()};
}

void PhysicsWorld::Impl::updatePeople(double t) {
  moves.clear();
  for (std::size_t i = 0; i < people.size(); ++i) {
    const std::optional<humans::Timeline>& timeline = scenario.humans[i].timeline;
    if (!timeline) continue;
    people[i] = humans::buildHuman(timeline->at(scenario.planner.snapshot_time + t));
    const auto& parts = people[i].parts();
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const std::size_t o = first_part[i] + k;
      obstacles[o].root_T_obstacle = parts[k].root_T_obstacle;
      // The kinematic body follows during the next step (Bullet derives its velocity from the
      // move, so a person walking into a balloon or the arm pushes with that speed).
      moves.push_back({static_cast<std::size_t>(slots[o].ref.index), toPose(parts[k].root_T_obstacle)});
    }
  }
}

// After the module's reset or step: the link poses and the balloons' obstacles from its readout.
void PhysicsWorld::Impl::updateLinkPoses() {
  const std::size_t n = body_of_link.size();
  link_poses.resize(n);
  body_pose.resize(body_raw.size());
  for (std::size_t b = 0; b < body_raw.size(); ++b) body_pose[b] = toEigen(body_raw[b]);
  for (std::size_t l = 0; l < n; ++l) link_poses[l] = body_pose[static_cast<std::size_t>(body_of_link[l])] * body_T_link[l];
  // The balloons' obstacles follow their bodies.
  for (std::size_t o = 0; o < slots.size(); ++o) {
    const ObstacleSlot& s = slots[o];
    if (s.ref.kind == kSafeplanPhysicsBalloonBody) {
      obstacles[o].root_T_obstacle = toEigen(balloon_raw[static_cast<std::size_t>(s.ref.index)]) * s.object_T_obstacle;
    }
  }
}

std::string PhysicsWorld::Impl::otherName(int kind, int index, int child) const {
  const auto i = static_cast<std::size_t>(index);
  switch (kind) {
    case kSafeplanPhysicsStatic: return obstacles[obstacle_of_static[i]].name;
    case kSafeplanPhysicsKinematic: return obstacles[obstacle_of_kinematic[i]].name;
    case kSafeplanPhysicsBalloonBody: {
      const BalloonSpec& b = scenario.simulation.balloons[i];
      return scenario.scene.obstacles[child == 1 ? b.rod : b.balloon].name;  // compound child 0: the sphere
    }
    case kSafeplanPhysicsFloor: return "floor";
    default: return "robot";
  }
}

void PhysicsWorld::Impl::collectContacts() {
  contacts.clear();
  std::map<std::pair<std::string, std::string>, double> sum;
  const auto& links = scenario.scene.robot->links();
  const SafeplanPhysicsContactPoint* points = nullptr;
  const std::size_t count = bullet.contacts(world, &points);
  for (std::size_t p = 0; p < count; ++p) {
    const SafeplanPhysicsContactPoint& pt = points[p];
    // Speculative points (still apart) that took no impulse are not contacts.
    if (pt.distance > 0 && pt.applied_impulse <= 0) continue;
    const auto& children = compound_children[static_cast<std::size_t>(pt.body)];
    const int link = (pt.child >= 0 && static_cast<std::size_t>(pt.child) < children.size())
                         ? children[static_cast<std::size_t>(pt.child)].first
                         : children.front().first;
    sum[{links[static_cast<std::size_t>(link)].name, otherName(pt.other_kind, pt.other_index, pt.other_child)}] +=
        pt.applied_impulse;
  }
  for (const auto& [key, impulse] : sum) contacts.push_back({key.first, key.second, impulse});
}

PhysicsWorld::PhysicsWorld(const Scenario& scenario, PhysicsOptions options)
    : impl_(std::make_unique<Impl>(scenario, options)) {
  if (!(options.physics_rate > 0) || !std::isfinite(options.physics_rate)) {
    throw SettingError("physics_rate", "expected a positive, finite rate [Hz]");
  }
  if (!(options.shape_margin > 0)) throw std::invalid_argument("shape margin must be positive");
  impl_->h = 1.0 / options.physics_rate;
  impl_->build();
  resetRobot(scenario.start);
}

PhysicsWorld::~PhysicsWorld() = default;

const Scenario& PhysicsWorld::scenario() const { return impl_->scenario; }
const PhysicsOptions& PhysicsWorld::options() const { return impl_->options; }
double PhysicsWorld::time() const { return impl_->time; }
double PhysicsWorld::timeStep() const { return impl_->h; }

void PhysicsWorld::resetRobot(const Eigen::VectorXd& q) {
  Impl& m = *impl_;
  const JointGroup& group = *m.scenario.scene.group;
  if (static_cast<std::size_t>(q.size()) != group.dof()) throw std::invalid_argument("resetRobot: wrong number of joint values");
  Eigen::VectorXd all = m.scenario.reference;
  if (all.size() == 0) all = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.scenario.scene.robot->joints().size()));
  for (std::size_t g = 0; g < group.dof(); ++g) all[group.modelJointIndices()[g]] = q[static_cast<Eigen::Index>(g)];
  for (std::size_t b = 1; b < m.model_joint_of_body.size(); ++b) {
    const double v = all[m.model_joint_of_body[b]];
    m.in_q[b - 1] = v;
    m.target_q[b] = v;
    m.target_qd[b] = 0.0;
  }
  SafeplanPhysicsReadout out = m.readout();
  m.bullet.reset_joints(m.world, m.in_q.data(), &out);
  m.updateLinkPoses();
}

void PhysicsWorld::setTargets(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  Impl& m = *impl_;
  const JointGroup& group = *m.scenario.scene.group;
  for (std::size_t g = 0; g < group.dof(); ++g) {
    const auto b = static_cast<std::size_t>(m.body_of_model_joint[static_cast<std::size_t>(group.modelJointIndices()[g])]);
    m.target_q[b] = q[static_cast<Eigen::Index>(g)];
    m.target_qd[b] = qdot[static_cast<Eigen::Index>(g)];
  }
}

void PhysicsWorld::step() {
  Impl& m = *impl_;
  const double t_next = static_cast<double>(m.steps + 1) * m.h;
  m.updatePeople(t_next);
  for (std::size_t b = 1; b < m.target_q.size(); ++b) {
    m.in_q[b - 1] = m.target_q[b];
    m.in_qd[b - 1] = m.target_qd[b];
    // The URDF joint damping as a torque against the joint's velocity now.
    m.in_torque[b - 1] = -m.damping_of_body[b] * m.joint_qd[b - 1];
  }
  // The balloons' torsional springs: back towards the rest pose, against the swing.
  for (std::size_t i = 0; i < m.balloon_raw.size(); ++i) {
    const BalloonSpec& spec = m.scenario.simulation.balloons[i];
    const Eigen::AngleAxisd tilt(toEigen(m.balloon_raw[i]).linear());
    const Eigen::Vector3d rotation = tilt.angle() * tilt.axis();
    const Eigen::Vector3d omega(m.balloon_w[3 * i], m.balloon_w[3 * i + 1], m.balloon_w[3 * i + 2]);
    const Eigen::Vector3d torque = -spec.stiffness * rotation - spec.damping * omega;
    copy3(&m.in_balloon_torque[3 * i], torque);
  }
  SafeplanPhysicsStepInput in{};
  in.moves = m.moves.data();
  in.move_count = m.moves.size();
  in.target_positions = m.in_q.data();
  in.target_velocities = m.in_qd.data();
  in.position_gain = m.options.motor_position_gain;
  in.velocity_gain = m.options.motor_velocity_gain;
  in.joint_torques = m.in_torque.data();
  in.balloon_torques = m.in_balloon_torque.data();
  in.time_step = m.h;
  SafeplanPhysicsReadout out = m.readout();
  m.bullet.step(m.world, &in, &out);
  ++m.steps;
  m.time = t_next;
  m.updateLinkPoses();
  m.collectContacts();
}

Eigen::VectorXd PhysicsWorld::groupPositions() const {
  const JointGroup& group = *impl_->scenario.scene.group;
  Eigen::VectorXd q(static_cast<Eigen::Index>(group.dof()));
  for (std::size_t g = 0; g < group.dof(); ++g) {
    const int b = impl_->body_of_model_joint[static_cast<std::size_t>(group.modelJointIndices()[g])];
    q[static_cast<Eigen::Index>(g)] = impl_->joint_q[static_cast<std::size_t>(b - 1)];
  }
  return q;
}

Eigen::VectorXd PhysicsWorld::groupVelocities() const {
  const JointGroup& group = *impl_->scenario.scene.group;
  Eigen::VectorXd v(static_cast<Eigen::Index>(group.dof()));
  for (std::size_t g = 0; g < group.dof(); ++g) {
    const int b = impl_->body_of_model_joint[static_cast<std::size_t>(group.modelJointIndices()[g])];
    v[static_cast<Eigen::Index>(g)] = impl_->joint_qd[static_cast<std::size_t>(b - 1)];
  }
  return v;
}

const std::vector<Eigen::Isometry3d>& PhysicsWorld::linkPoses() const { return impl_->link_poses; }
const std::vector<Obstacle>& PhysicsWorld::obstacles() const { return impl_->obstacles; }
const std::vector<humans::HumanModel>& PhysicsWorld::humans() const { return impl_->people; }
Eigen::Vector3d PhysicsWorld::balloonCentre(std::size_t i) const {
  const double* c = impl_->balloon_raw.at(i).translation;
  return Eigen::Vector3d(c[0], c[1], c[2]);
}
Eigen::Vector3d PhysicsWorld::balloonRestCentre(std::size_t i) const { return impl_->balloon_rest.at(i); }
const std::vector<Contact>& PhysicsWorld::contacts() const { return impl_->contacts; }

double PhysicsWorld::closestDistance(int link, std::size_t obstacle) const {
  const Impl& m = *impl_;
  const auto& prims = m.link_primitives[static_cast<std::size_t>(link)];
  const Impl::ObstacleSlot& slot = m.slots[obstacle];
  const SafeplanPhysicsPose tb = toPose(m.obstacles[obstacle].root_T_obstacle);
  double best = std::numeric_limits<double>::infinity();
  for (const Impl::Primitive& p : prims) {
    // Bullet's GJK (and EPA when the shapes overlap) in the module: physics_module.hpp.
    const SafeplanPhysicsPose ta = toPose(m.link_poses[static_cast<std::size_t>(link)] * p.link_T_shape);
    double d;
    if (!m.bullet.closest_distance(m.world, p.index, &ta, slot.ref, &tb, &d)) continue;
    best = std::min(best, d);
  }
  return best;
}

}  // namespace safeplan::sim
