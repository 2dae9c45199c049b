#include "safeplan/sim/physics_world.hpp"

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "safeplan/base/error.hpp"
#include "safeplan/humans/awareness.hpp"
#include "safeplan/humans/human_model.hpp"

namespace safeplan::sim {
namespace {

btVector3 toBt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}
btTransform toBt(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  btMatrix3x3 m(static_cast<btScalar>(r(0, 0)), static_cast<btScalar>(r(0, 1)), static_cast<btScalar>(r(0, 2)),
                static_cast<btScalar>(r(1, 0)), static_cast<btScalar>(r(1, 1)), static_cast<btScalar>(r(1, 2)),
                static_cast<btScalar>(r(2, 0)), static_cast<btScalar>(r(2, 1)), static_cast<btScalar>(r(2, 2)));
  return btTransform(m, toBt(Eigen::Vector3d(t.translation())));
}
btQuaternion toBtQuat(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  return btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()), static_cast<btScalar>(q.z()),
                      static_cast<btScalar>(q.w()));
}
Eigen::Vector3d toEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
Eigen::Isometry3d toEigen(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& m = t.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = m[i][j];
  }
  // Float rotations drift from orthonormal by ~1e-7; re-orthonormalize so poses stay proper.
  const Eigen::Quaterniond q(out.linear());
  out.linear() = q.normalized().toRotationMatrix();
  out.translation() = toEigen(t.getOrigin());
  return out;
}

// Collision filter groups: who touches whom.
constexpr int kRobot = 1 << 6, kObject = 1 << 7, kBalloon = 1 << 8, kHuman = 1 << 9, kFloor = 1 << 10;
constexpr int kRobotMask = kObject | kBalloon | kHuman | kFloor;
constexpr int kObjectMask = kRobot | kBalloon;
constexpr int kBalloonMask = kRobot | kObject | kBalloon | kHuman;  // not the floor: the hinge holds the rod there
constexpr int kHumanMask = kRobot | kBalloon;
constexpr int kFloorMask = kRobot;

// What a collision object is (its user index) for naming contacts.
enum ObjectKind { kKindObstacle = 1, kKindBalloon = 2, kKindFloor = 3 };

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

  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> statics;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;

  // Robot.
  std::unique_ptr<btMultiBody> robot;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;  // per Bullet link (movable joint)
  std::vector<int> body_of_link;                  // URDF link -> body (0 = base, b = Bullet link b-1)
  std::vector<Eigen::Isometry3d> body_T_link;     // URDF link frame in its body's (COM) frame
  std::vector<int> model_joint_of_body;           // body -> RobotModel joint index (-1 for base)
  std::vector<int> body_of_model_joint;           // RobotModel joint -> body
  std::vector<double> damping_of_body;            // URDF joint damping [N m s/rad]
  std::vector<std::pair<int, int>> primitive_owner;  // body compound child -> (URDF link, primitive)
  std::vector<std::vector<std::pair<int, int>>> compound_children;  // per body: (link, primitive)
  struct Primitive {
    const btConvexShape* shape;
    Eigen::Isometry3d link_T_shape;
  };
  std::vector<std::vector<Primitive>> link_primitives;  // per URDF link
  std::vector<double> target_q, target_qd;              // per body (index 0 unused)
  std::vector<Eigen::Isometry3d> link_poses;
  // Scratch of updateLinkPoses(), kept to avoid allocating every physics step.
  btAlignedObjectArray<btQuaternion> fk_world_to_local;
  btAlignedObjectArray<btVector3> fk_local_origin;
  std::vector<Eigen::Isometry3d> body_pose;

  // Obstacles (allObstacles order) and how to find their pose.
  struct ObstacleSlot {
    const btCollisionObject* object = nullptr;
    const btConvexShape* shape = nullptr;
    Eigen::Isometry3d object_T_obstacle = Eigen::Isometry3d::Identity();
  };
  std::vector<Obstacle> obstacles;
  std::vector<ObstacleSlot> slots;
  std::vector<humans::HumanModel> people;
  std::vector<std::size_t> first_part;       // per person: obstacles index of their first part
  std::vector<btRigidBody*> part_bodies;     // per obstacle index of a part (nullptr otherwise)
  std::vector<btRigidBody*> balloon_bodies;  // per balloon
  std::vector<Eigen::Vector3d> balloon_rest;
  std::vector<Contact> contacts;

  Impl(const Scenario& sc, PhysicsOptions opt) : scenario(sc), options(opt) {}

  ~Impl() {
    for (auto& m : motors) world.removeMultiBodyConstraint(m.get());
    if (robot) world.removeMultiBody(robot.get());
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    for (auto& c : constraints) world.removeConstraint(c.get());
    for (auto& b : bodies) world.removeRigidBody(b.get());
    for (auto& s : statics) world.removeCollisionObject(s.get());
  }

  btConvexShape* makeShape(const Shape& s) {
    std::unique_ptr<btConvexShape> out;
    const auto m = static_cast<btScalar>(options.shape_margin);
    switch (s.type) {
      case ShapeType::Box: {
        out = std::make_unique<btBoxShape>(toBt(Eigen::Vector3d(0.5 * s.size)));
        out->setMargin(m);  // btBoxShape keeps its outer extents when the margin changes
        break;
      }
      case ShapeType::Cylinder: {
        out = std::make_unique<btCylinderShapeZ>(btVector3(static_cast<btScalar>(s.radius), static_cast<btScalar>(s.radius),
                                                           static_cast<btScalar>(0.5 * s.length)));
        out->setMargin(m);
        break;
      }
      case ShapeType::Sphere: out = std::make_unique<btSphereShape>(static_cast<btScalar>(s.radius)); break;
      case ShapeType::Capsule:
        out = std::make_unique<btCapsuleShapeZ>(static_cast<btScalar>(s.radius), static_cast<btScalar>(s.length));
        break;
    }
    btConvexShape* raw = out.get();
    shapes.push_back(std::move(out));
    return raw;
  }

  void buildRobot();
  void buildObstacles();
  void updatePeople(double t);
  void updateLinkPoses();
  void collectContacts();
  std::string otherName(const btCollisionObject* o, int child) const;
};

void PhysicsWorld::Impl::buildRobot() {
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
  robot = std::make_unique<btMultiBody>(static_cast<int>(bodies_n - 1), static_cast<btScalar>(std::max(mass[0].mass, 1.0)),
                                        btVector3(1, 1, 1), true, false);
  robot->setBaseWorldTransform(btTransform::getIdentity());
  robot->setHasSelfCollision(false);  // the planner rules self-collision out; the body boxes overlap the shoulders by design
  robot->setLinearDamping(0);
  robot->setAngularDamping(0);
  robot->setCanSleep(false);

  model_joint_of_body.assign(bodies_n, -1);
  body_of_model_joint.assign(model.joints().size(), -1);
  damping_of_body.assign(bodies_n, 0.0);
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
    const int parent_index = static_cast<int>(pb) - 1;
    const int i = static_cast<int>(b) - 1;
    if (link.joint_type == JointType::Prismatic) {
      robot->setupPrismatic(i, static_cast<btScalar>(mass[b].mass), toBt(diagonal[b]), parent_index, toBtQuat(this_R_parent),
                            toBt(axis), toBt(Eigen::Vector3d(parent_T_joint.translation())), toBt(pivot_to_com), true);
    } else {
      robot->setupRevolute(i, static_cast<btScalar>(mass[b].mass), toBt(diagonal[b]), parent_index, toBtQuat(this_R_parent),
                           toBt(axis), toBt(Eigen::Vector3d(parent_T_joint.translation())), toBt(pivot_to_com), true);
    }
    model_joint_of_body[b] = link.joint;
    body_of_model_joint[static_cast<std::size_t>(link.joint)] = static_cast<int>(b);
    damping_of_body[b] = model.joints()[static_cast<std::size_t>(link.joint)].damping;
  }
  robot->finalizeMultiDof();
  world.addMultiBody(robot.get(), kRobot, kRobotMask);

  // Colliders: every primitive of the body's links in one compound, in the body's COM frame.
  body_of_link = owner;
  body_T_link.resize(n);
  link_primitives.assign(n, {});
  compound_children.assign(bodies_n, {});
  std::vector<btCompoundShape*> compounds(bodies_n, nullptr);
  for (std::size_t l = 0; l < n; ++l) {
    const auto b = static_cast<std::size_t>(owner[l]);
    body_T_link[l] = link_T_body[b].inverse() * owner_T_link[l];
    for (std::size_t k = 0; k < links[l].collisions.size(); ++k) {
      const CollisionPrimitive& prim = links[l].collisions[k];
      btConvexShape* shape = makeShape(prim.shape);
      link_primitives[l].push_back({shape, prim.link_T_shape});
      if (!compounds[b]) {
        auto c = std::make_unique<btCompoundShape>();
        compounds[b] = c.get();
        shapes.push_back(std::move(c));
      }
      compounds[b]->addChildShape(toBt(body_T_link[l] * prim.link_T_shape), shape);
      compound_children[b].push_back({static_cast<int>(l), static_cast<int>(k)});
    }
  }
  for (std::size_t b = 0; b < bodies_n; ++b) {
    if (!compounds[b]) continue;
    auto col = std::make_unique<btMultiBodyLinkCollider>(robot.get(), static_cast<int>(b) - 1);
    col->setCollisionShape(compounds[b]);
    col->setFriction(0.5);
    if (b == 0) {
      robot->setBaseCollider(col.get());
      // The fixed base only meets what moves.
      world.addCollisionObject(col.get(), kRobot, kBalloon | kHuman);
    } else {
      robot->getLink(static_cast<int>(b) - 1).m_collider = col.get();
      world.addCollisionObject(col.get(), kRobot, kRobotMask);
    }
    colliders.push_back(std::move(col));
  }

  // Motors: one per movable joint, the impulse per step bounded by the URDF effort.
  target_q.assign(bodies_n, 0.0);
  target_qd.assign(bodies_n, 0.0);
  motors.resize(bodies_n);
  for (std::size_t b = 1; b < bodies_n; ++b) {
    const double effort = model.joints()[static_cast<std::size_t>(model_joint_of_body[b])].limits.effort;
    const double max_impulse = (effort > 0 ? effort : 1e4) * h;
    auto motor = std::make_unique<btMultiBodyJointMotor>(robot.get(), static_cast<int>(b) - 1, btScalar(0),
                                                         static_cast<btScalar>(max_impulse));
    world.addMultiBodyConstraint(motor.get());
    motors[b] = std::move(motor);
  }
}

void PhysicsWorld::Impl::buildObstacles() {
  obstacles = scenario.allObstacles();
  slots.resize(obstacles.size());
  part_bodies.assign(obstacles.size(), nullptr);
  const auto& objects = scenario.scene.obstacles;
  std::vector<int> balloon_of(objects.size(), -1);  // object -> balloon spec using it
  for (std::size_t i = 0; i < scenario.simulation.balloons.size(); ++i) {
    balloon_of[scenario.simulation.balloons[i].balloon] = static_cast<int>(i);
    balloon_of[scenario.simulation.balloons[i].rod] = static_cast<int>(i);
  }
  // Static objects.
  for (std::size_t o = 0; o < objects.size(); ++o) {
    if (balloon_of[o] >= 0) continue;
    auto obj = std::make_unique<btCollisionObject>();
    btConvexShape* shape = makeShape(objects[o].shape);
    obj->setCollisionShape(shape);
    obj->setWorldTransform(toBt(objects[o].root_T_obstacle));
    obj->setUserIndex(kKindObstacle);
    obj->setUserIndex2(static_cast<int>(o));
    obj->setFriction(0.5);
    world.addCollisionObject(obj.get(), kObject, kObjectMask);
    slots[o] = {obj.get(), shape, Eigen::Isometry3d::Identity()};
    statics.push_back(std::move(obj));
  }
  // Balloons: sphere and rod in one body whose frame is at the balloon's centre (the rod's
  // mass is neglected: all of `mass` is the balloon's, a thin shell, I = 2/3 m r^2).
  for (std::size_t i = 0; i < scenario.simulation.balloons.size(); ++i) {
    const BalloonSpec& spec = scenario.simulation.balloons[i];
    const Obstacle& ball = objects[spec.balloon];
    const Obstacle& rod = objects[spec.rod];
    Eigen::Isometry3d root_T_body = Eigen::Isometry3d::Identity();
    root_T_body.translation() = ball.root_T_obstacle.translation();
    auto compound = std::make_unique<btCompoundShape>();
    btConvexShape* sphere = makeShape(ball.shape);
    btConvexShape* stick = makeShape(rod.shape);
    const Eigen::Isometry3d body_T_ball = root_T_body.inverse() * ball.root_T_obstacle;
    const Eigen::Isometry3d body_T_rod = root_T_body.inverse() * rod.root_T_obstacle;
    compound->addChildShape(toBt(body_T_ball), sphere);
    compound->addChildShape(toBt(body_T_rod), stick);
    const double inertia = 2.0 / 3.0 * spec.mass * ball.shape.radius * ball.shape.radius;
    auto state = std::make_unique<btDefaultMotionState>(toBt(root_T_body));
    btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(spec.mass), state.get(), compound.get(),
                                                  btVector3(1, 1, 1) * static_cast<btScalar>(inertia));
    info.m_friction = 0.5;
    auto body = std::make_unique<btRigidBody>(info);
    body->setActivationState(DISABLE_DEACTIVATION);
    body->setUserIndex(kKindBalloon);
    body->setUserIndex2(static_cast<int>(i));
    world.addRigidBody(body.get(), kBalloon, kBalloonMask);
    // The hinge: the rod's lower end stays where it is.
    const Eigen::Vector3d half = rod.root_T_obstacle.linear().col(2) * (0.5 * rod.shape.length);
    const Eigen::Vector3d c = rod.root_T_obstacle.translation();
    const Eigen::Vector3d bottom = half.z() >= 0 ? Eigen::Vector3d(c - half) : Eigen::Vector3d(c + half);
    auto hinge = std::make_unique<btPoint2PointConstraint>(*body, toBt(Eigen::Vector3d(root_T_body.inverse() * bottom)));
    world.addConstraint(hinge.get());
    constraints.push_back(std::move(hinge));
    slots[spec.balloon] = {body.get(), sphere, body_T_ball};
    slots[spec.rod] = {body.get(), stick, body_T_rod};
    balloon_bodies.push_back(body.get());
    balloon_rest.push_back(root_T_body.translation());
    shapes.push_back(std::move(compound));
    motion_states.push_back(std::move(state));
    bodies.push_back(std::move(body));
  }
  // People: one kinematic body per part.
  for (const ScenarioHuman& h : scenario.humans) people.push_back(h.model);
  std::size_t index = objects.size();
  for (const auto& person : people) {
    first_part.push_back(index);
    for (const Obstacle& part : person.parts()) {
      btConvexShape* shape = makeShape(part.shape);
      auto state = std::make_unique<btDefaultMotionState>(toBt(part.root_T_obstacle));
      btRigidBody::btRigidBodyConstructionInfo info(0, state.get(), shape);
      auto body = std::make_unique<btRigidBody>(info);
      body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      body->setActivationState(DISABLE_DEACTIVATION);
      body->setUserIndex(kKindObstacle);
      body->setUserIndex2(static_cast<int>(index));
      world.addRigidBody(body.get(), kHuman, kHumanMask);
      slots[index] = {body.get(), shape, Eigen::Isometry3d::Identity()};
      part_bodies[index] = body.get();
      motion_states.push_back(std::move(state));
      bodies.push_back(std::move(body));
      ++index;
    }
  }
  // Floor.
  auto plane = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), static_cast<btScalar>(scenario.floor_z));
  auto floor = std::make_unique<btCollisionObject>();
  floor->setCollisionShape(plane.get());
  floor->setUserIndex(kKindFloor);
  floor->setFriction(0.8);
  world.addCollisionObject(floor.get(), kFloor, kFloorMask);
  shapes.push_back(std::move(plane));
  statics.push_back(std::move(floor));
}

void PhysicsWorld::Impl::updatePeople(double t) {
  for (std::size_t i = 0; i < people.size(); ++i) {
    const std::optional<humans::Timeline>& timeline = scenario.humans[i].timeline;
    if (!timeline) continue;
    people[i] = humans::buildHuman(timeline->at(scenario.planner.snapshot_time + t));
    const auto& parts = people[i].parts();
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const std::size_t o = first_part[i] + k;
      obstacles[o].root_T_obstacle = parts[k].root_T_obstacle;
      btRigidBody* body = part_bodies[o];
      // Kinematic bodies move through their motion state: Bullet derives their velocity from
      // the change, so a person walking into a balloon or the arm pushes with that speed.
      body->getMotionState()->setWorldTransform(toBt(parts[k].root_T_obstacle));
    }
  }
}

void PhysicsWorld::Impl::updateLinkPoses() {
  robot->forwardKinematics(fk_world_to_local, fk_local_origin);
  robot->updateCollisionObjectWorldTransforms(fk_world_to_local, fk_local_origin);
  const std::size_t n = body_of_link.size();
  link_poses.resize(n);
  body_pose.resize(static_cast<std::size_t>(robot->getNumLinks()) + 1);
  body_pose[0] = toEigen(robot->getBaseWorldTransform());
  for (int i = 0; i < robot->getNumLinks(); ++i) body_pose[static_cast<std::size_t>(i) + 1] = toEigen(robot->getLink(i).m_cachedWorldTransform);
  for (std::size_t l = 0; l < n; ++l) link_poses[l] = body_pose[static_cast<std::size_t>(body_of_link[l])] * body_T_link[l];
  // The balloons' obstacles follow their bodies.
  for (std::size_t o = 0; o < slots.size(); ++o) {
    const ObstacleSlot& s = slots[o];
    if (s.object && s.object->getUserIndex() == kKindBalloon) {
      obstacles[o].root_T_obstacle = toEigen(s.object->getWorldTransform()) * s.object_T_obstacle;
    }
  }
}

std::string PhysicsWorld::Impl::otherName(const btCollisionObject* o, int child) const {
  switch (o->getUserIndex()) {
    case kKindObstacle: return obstacles[static_cast<std::size_t>(o->getUserIndex2())].name;
    case kKindBalloon: {
      const BalloonSpec& b = scenario.simulation.balloons[static_cast<std::size_t>(o->getUserIndex2())];
      return scenario.scene.obstacles[child == 1 ? b.rod : b.balloon].name;  // compound child 0: the sphere
    }
    case kKindFloor: return "floor";
    default: return "robot";
  }
}

void PhysicsWorld::Impl::collectContacts() {
  contacts.clear();
  std::map<std::pair<std::string, std::string>, double> sum;
  const auto& links = scenario.scene.robot->links();
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const auto* ca = btMultiBodyLinkCollider::upcast(a);
    const auto* cb = btMultiBodyLinkCollider::upcast(b);
    if ((ca != nullptr) == (cb != nullptr)) continue;  // not robot vs something else
    const bool robot_first = ca != nullptr;
    const btMultiBodyLinkCollider* col = robot_first ? ca : cb;
    const btCollisionObject* other = robot_first ? b : a;
    const auto body = static_cast<std::size_t>(col->m_link + 1);
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& pt = manifold->getContactPoint(p);
      // Speculative points (still apart) that took no impulse are not contacts.
      if (pt.getDistance() > 0 && pt.getAppliedImpulse() <= 0) continue;
      const int robot_child = robot_first ? pt.m_index0 : pt.m_index1;
      const int other_child = robot_first ? pt.m_index1 : pt.m_index0;
      const auto& children = compound_children[body];
      const int link = (robot_child >= 0 && static_cast<std::size_t>(robot_child) < children.size())
                           ? children[static_cast<std::size_t>(robot_child)].first
                           : children.front().first;
      sum[{links[static_cast<std::size_t>(link)].name, otherName(other, other_child)}] += pt.getAppliedImpulse();
    }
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
  impl_->world.setGravity(btVector3(0, 0, static_cast<btScalar>(-options.gravity)));
  impl_->buildRobot();
  impl_->buildObstacles();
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
    m.robot->setJointPos(static_cast<int>(b) - 1, static_cast<btScalar>(v));
    m.robot->setJointVel(static_cast<int>(b) - 1, 0);
    m.target_q[b] = v;
    m.target_qd[b] = 0.0;
  }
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
  for (std::size_t b = 1; b < m.motors.size(); ++b) {
    m.motors[b]->setPositionTarget(static_cast<btScalar>(m.target_q[b]), static_cast<btScalar>(m.options.motor_position_gain));
    m.motors[b]->setVelocityTarget(static_cast<btScalar>(m.target_qd[b]), static_cast<btScalar>(m.options.motor_velocity_gain));
    const int i = static_cast<int>(b) - 1;
    m.robot->addJointTorque(i, static_cast<btScalar>(-m.damping_of_body[b] * m.robot->getJointVel(i)));
  }
  // The balloons' torsional springs: back towards upright, against the swing.
  for (btRigidBody* body : m.balloon_bodies) {
    const BalloonSpec& spec = m.scenario.simulation.balloons[static_cast<std::size_t>(body->getUserIndex2())];
    const Eigen::AngleAxisd tilt(toEigen(body->getWorldTransform()).linear());
    const Eigen::Vector3d rotation = tilt.angle() * tilt.axis();
    const Eigen::Vector3d torque = -spec.stiffness * rotation - spec.damping * toEigen(body->getAngularVelocity());
    body->applyTorque(toBt(torque));
  }
  m.world.stepSimulation(static_cast<btScalar>(m.h), 0);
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
    q[static_cast<Eigen::Index>(g)] = impl_->robot->getJointPos(b - 1);
  }
  return q;
}

Eigen::VectorXd PhysicsWorld::groupVelocities() const {
  const JointGroup& group = *impl_->scenario.scene.group;
  Eigen::VectorXd v(static_cast<Eigen::Index>(group.dof()));
  for (std::size_t g = 0; g < group.dof(); ++g) {
    const int b = impl_->body_of_model_joint[static_cast<std::size_t>(group.modelJointIndices()[g])];
    v[static_cast<Eigen::Index>(g)] = impl_->robot->getJointVel(b - 1);
  }
  return v;
}

const std::vector<Eigen::Isometry3d>& PhysicsWorld::linkPoses() const { return impl_->link_poses; }
const std::vector<Obstacle>& PhysicsWorld::obstacles() const { return impl_->obstacles; }
const std::vector<humans::HumanModel>& PhysicsWorld::humans() const { return impl_->people; }
Eigen::Vector3d PhysicsWorld::balloonCentre(std::size_t i) const {
  return toEigen(impl_->balloon_bodies.at(i)->getWorldTransform().getOrigin());
}
Eigen::Vector3d PhysicsWorld::balloonRestCentre(std::size_t i) const { return impl_->balloon_rest.at(i); }
const std::vector<Contact>& PhysicsWorld::contacts() const { return impl_->contacts; }

double PhysicsWorld::closestDistance(int link, std::size_t obstacle) const {
  const Impl& m = *impl_;
  const auto& prims = m.link_primitives[static_cast<std::size_t>(link)];
  const Impl::ObstacleSlot& slot = m.slots[obstacle];
  const btTransform tb = toBt(m.obstacles[obstacle].root_T_obstacle);
  double best = std::numeric_limits<double>::infinity();
  for (const Impl::Primitive& p : prims) {
    // btGjkEpaSolver2 runs GJK on the shapes without their margins (a sphere is its centre, a
    // capsule its segment) to a relative accuracy of 1e-4, and EPA when those cores overlap.
    // (btGjkPairDetector stops at a relative 1e-3: over a metre, a millimetre too long.)
    const btTransform ta = toBt(m.link_poses[static_cast<std::size_t>(link)] * p.link_T_shape);
    btGjkEpaSolver2::sResults r;
    double d;
    if (btGjkEpaSolver2::Distance(p.shape, ta, slot.shape, tb, btVector3(1, 0, 0), r)) {
      d = static_cast<double>(r.distance) - p.shape->getMargin() - slot.shape->getMargin();
    } else if (btGjkEpaSolver2::Penetration(p.shape, ta, slot.shape, tb, btVector3(1, 0, 0), r)) {
      d = static_cast<double>(r.distance);  // negative: the depth, margins included
    } else {
      continue;
    }
    best = std::min(best, d);
  }
  return best;
}

}  // namespace safeplan::sim
