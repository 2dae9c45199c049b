// libsafeplan_physics_bullet.so: every Bullet call of the physics harness (physics_module.hpp
// says why it is a module of its own). It knows nothing of the project but the plain structs
// of physics_module.hpp: PhysicsWorld::Impl (physics_world.cpp) works the world out in
// doubles, and this file turns each number into Bullet's float and makes the calls, in the
// order the world made them before it was split off, so that simulations stay bit for bit the
// same (the float conversions are where they were; nothing is computed here that was not
// computed by Bullet then).
#include <btBulletDynamicsCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <LinearMath/btConvexHullComputer.h>

#include <array>
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <vector>

#include "physics_module.hpp"

namespace {

void setError(char* error, std::size_t size, const char* text) {
  if (error && size > 0) std::snprintf(error, size, "%s", text);
}

btScalar f(double v) { return static_cast<btScalar>(v); }
btVector3 vec(const double v[3]) { return btVector3(f(v[0]), f(v[1]), f(v[2])); }
btTransform transform(const SafeplanPhysicsPose& p) {
  const double* r = p.rotation;
  const btMatrix3x3 m(f(r[0]), f(r[1]), f(r[2]), f(r[3]), f(r[4]), f(r[5]), f(r[6]), f(r[7]), f(r[8]));
  return btTransform(m, vec(p.translation));
}
void write(const btTransform& t, SafeplanPhysicsPose& out) {
  const btMatrix3x3& m = t.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.rotation[3 * i + j] = m[i][j];
  }
  for (int i = 0; i < 3; ++i) out.translation[i] = t.getOrigin()[i];
}

struct World {
  btScalar margin;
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
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;  // per Bullet link
  std::vector<const btConvexShape*> robot_primitives;
  // Scratch of update(), kept to avoid allocating every physics step.
  btAlignedObjectArray<btQuaternion> fk_world_to_local;
  btAlignedObjectArray<btVector3> fk_local_origin;

  // Everything else, in the description's arrays' order.
  std::vector<const btConvexShape*> static_shapes, kinematic_shapes;
  std::vector<std::array<const btConvexShape*, 2>> balloon_shapes;  // sphere, rod
  std::vector<btRigidBody*> balloon_bodies, kinematic_bodies;

  std::vector<SafeplanPhysicsContactPoint> contact_points;

  explicit World(const SafeplanPhysicsWorldDesc& d) : margin(f(d.shape_margin)) {}

  ~World() {
    for (auto& m : motors) world.removeMultiBodyConstraint(m.get());
    if (robot) world.removeMultiBody(robot.get());
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    for (auto& c : constraints) world.removeConstraint(c.get());
    for (auto& b : bodies) world.removeRigidBody(b.get());
    for (auto& s : statics) world.removeCollisionObject(s.get());
  }

  // A convex hull whose outer surface is the polytope's: Bullet puts its margin around a
  // btConvexHullShape's points (it would be that much larger on every side), so the hull is
  // first shrunk by the margin, every face moved inwards by it (btConvexHullComputer), and the
  // margin set to what it was shrunk by. The faces are then where the polytope's are and the
  // edges and corners are rounded by the margin, as a box's are; closest_distance(), which
  // takes the margins off the cores' distance, measures the shape itself. The clamp keeps a
  // thin hull (a face within twice the margin of its centre) from vanishing: it is shrunk by
  // less, and its margin is that much.
  std::unique_ptr<btConvexShape> makeHull(const SafeplanPhysicsShape& s) const {
    if (!s.vertices || s.vertex_count < 4) throw std::invalid_argument("a convex shape needs at least 4 vertices");
    btConvexHullComputer hull;
    const btScalar shrunk = hull.compute(s.vertices, static_cast<int>(3 * sizeof(double)), static_cast<int>(s.vertex_count),
                                         margin, btScalar(0.5));
    if (!(shrunk > 0) || hull.vertices.size() < 4) throw std::invalid_argument("a convex shape's points span no volume");
    auto out = std::make_unique<btConvexHullShape>(&hull.vertices[0][0], hull.vertices.size(), static_cast<int>(sizeof(btVector3)));
    out->setMargin(shrunk);
    return out;
  }

  btConvexShape* makeShape(const SafeplanPhysicsShape& s) {
    std::unique_ptr<btConvexShape> out;
    switch (s.type) {
      case kSafeplanPhysicsBox:
        out = std::make_unique<btBoxShape>(btVector3(f(0.5 * s.size[0]), f(0.5 * s.size[1]), f(0.5 * s.size[2])));
        out->setMargin(margin);  // btBoxShape keeps its outer extents when the margin changes
        break;
      case kSafeplanPhysicsCylinder:
        out = std::make_unique<btCylinderShapeZ>(btVector3(f(s.radius), f(s.radius), f(0.5 * s.length)));
        out->setMargin(margin);
        break;
      case kSafeplanPhysicsSphere: out = std::make_unique<btSphereShape>(f(s.radius)); break;
      case kSafeplanPhysicsCapsule: out = std::make_unique<btCapsuleShapeZ>(f(s.radius), f(s.length)); break;
      case kSafeplanPhysicsConvex: out = makeHull(s); break;
      default: throw std::invalid_argument("unknown shape type");
    }
    btConvexShape* raw = out.get();
    shapes.push_back(std::move(out));
    return raw;
  }

  void build(const SafeplanPhysicsWorldDesc& d);
  void buildRobot(const SafeplanPhysicsWorldDesc& d);
  void buildOthers(const SafeplanPhysicsWorldDesc& d);
  void update(SafeplanPhysicsReadout& out);
  void collectContacts();
  const btConvexShape* shapeOf(const SafeplanPhysicsShapeRef& ref) const;
};

void World::build(const SafeplanPhysicsWorldDesc& d) {
  world.setGravity(btVector3(0, 0, f(-d.gravity)));
  buildRobot(d);
  buildOthers(d);
}

void World::buildRobot(const SafeplanPhysicsWorldDesc& d) {
  const int n = static_cast<int>(d.link_count);
  for (int i = 0; i < n; ++i) {
    const SafeplanPhysicsLink& link = d.links[i];
    if (link.parent < -1 || link.parent >= i) throw std::invalid_argument("a link's parent must come before it");
    if (link.joint_type != kSafeplanPhysicsRevolute && link.joint_type != kSafeplanPhysicsPrismatic) {
      throw std::invalid_argument("unknown joint type");
    }
  }
  for (std::size_t p = 0; p < d.robot_primitive_count; ++p) {
    if (d.robot_primitives[p].body < 0 || d.robot_primitives[p].body > n) throw std::invalid_argument("a primitive's body is out of range");
  }
  // The fixed base: its frame is the world frame itself.
  robot = std::make_unique<btMultiBody>(n, f(d.base_mass), btVector3(1, 1, 1), true, false);
  robot->setBaseWorldTransform(btTransform::getIdentity());
  robot->setHasSelfCollision(false);  // the planner rules self-collision out; the body boxes overlap the shoulders by design
  robot->setLinearDamping(0);
  robot->setAngularDamping(0);
  robot->setCanSleep(false);
  for (int i = 0; i < n; ++i) {
    const SafeplanPhysicsLink& link = d.links[i];
    const double* q = link.parent_to_this;
    const btQuaternion rotation(f(q[0]), f(q[1]), f(q[2]), f(q[3]));
    if (link.joint_type == kSafeplanPhysicsPrismatic) {
      robot->setupPrismatic(i, f(link.mass), vec(link.inertia), link.parent, rotation, vec(link.joint_axis),
                            vec(link.parent_com_to_joint), vec(link.joint_to_com), true);
    } else {
      robot->setupRevolute(i, f(link.mass), vec(link.inertia), link.parent, rotation, vec(link.joint_axis),
                           vec(link.parent_com_to_joint), vec(link.joint_to_com), true);
    }
  }
  robot->finalizeMultiDof();
  world.addMultiBody(robot.get(), d.robot_links.group, d.robot_links.mask);

  // Colliders: each body's primitives in one compound, in the body's COM frame.
  const auto bodies_n = static_cast<std::size_t>(n) + 1;
  std::vector<btCompoundShape*> compounds(bodies_n, nullptr);
  for (std::size_t p = 0; p < d.robot_primitive_count; ++p) {
    const SafeplanPhysicsRobotPrimitive& prim = d.robot_primitives[p];
    const auto b = static_cast<std::size_t>(prim.body);
    btConvexShape* shape = makeShape(prim.shape);
    robot_primitives.push_back(shape);
    if (!compounds[b]) {
      auto c = std::make_unique<btCompoundShape>();
      compounds[b] = c.get();
      shapes.push_back(std::move(c));
    }
    compounds[b]->addChildShape(transform(prim.body_T_shape), shape);
  }
  for (std::size_t b = 0; b < bodies_n; ++b) {
    if (!compounds[b]) continue;
    auto col = std::make_unique<btMultiBodyLinkCollider>(robot.get(), static_cast<int>(b) - 1);
    col->setCollisionShape(compounds[b]);
    col->setFriction(f(d.robot_friction));
    if (b == 0) {
      robot->setBaseCollider(col.get());
      world.addCollisionObject(col.get(), d.robot_base.group, d.robot_base.mask);
    } else {
      robot->getLink(static_cast<int>(b) - 1).m_collider = col.get();
      world.addCollisionObject(col.get(), d.robot_links.group, d.robot_links.mask);
    }
    colliders.push_back(std::move(col));
  }

  // Motors: one per joint, the impulse per step bounded.
  for (int i = 0; i < n; ++i) {
    auto motor = std::make_unique<btMultiBodyJointMotor>(robot.get(), i, btScalar(0), f(d.links[i].motor_max_impulse));
    world.addMultiBodyConstraint(motor.get());
    motors.push_back(std::move(motor));
  }
}

void World::buildOthers(const SafeplanPhysicsWorldDesc& d) {
  for (std::size_t j = 0; j < d.static_count; ++j) {
    const SafeplanPhysicsObject& o = d.statics[j];
    auto obj = std::make_unique<btCollisionObject>();
    btConvexShape* shape = makeShape(o.shape);
    obj->setCollisionShape(shape);
    obj->setWorldTransform(transform(o.root_T_object));
    obj->setUserIndex(kSafeplanPhysicsStatic);
    obj->setUserIndex2(static_cast<int>(j));
    obj->setFriction(f(d.static_friction));
    world.addCollisionObject(obj.get(), d.static_filter.group, d.static_filter.mask);
    static_shapes.push_back(shape);
    statics.push_back(std::move(obj));
  }
  for (std::size_t i = 0; i < d.balloon_count; ++i) {
    const SafeplanPhysicsBalloon& spec = d.balloons[i];
    auto compound = std::make_unique<btCompoundShape>();
    btConvexShape* sphere = makeShape(spec.ball);
    btConvexShape* stick = makeShape(spec.rod);
    compound->addChildShape(transform(spec.body_T_ball), sphere);  // child 0
    compound->addChildShape(transform(spec.body_T_rod), stick);    // child 1
    auto state = std::make_unique<btDefaultMotionState>(transform(spec.root_T_body));
    btRigidBody::btRigidBodyConstructionInfo info(f(spec.mass), state.get(), compound.get(), btVector3(1, 1, 1) * f(spec.inertia));
    info.m_friction = f(d.balloon_friction);
    auto body = std::make_unique<btRigidBody>(info);
    body->setActivationState(DISABLE_DEACTIVATION);
    body->setUserIndex(kSafeplanPhysicsBalloonBody);
    body->setUserIndex2(static_cast<int>(i));
    world.addRigidBody(body.get(), d.balloon_filter.group, d.balloon_filter.mask);
    auto hinge = std::make_unique<btPoint2PointConstraint>(*body, vec(spec.hinge_pivot));
    world.addConstraint(hinge.get());
    constraints.push_back(std::move(hinge));
    balloon_shapes.push_back({sphere, stick});
    balloon_bodies.push_back(body.get());
    shapes.push_back(std::move(compound));
    motion_states.push_back(std::move(state));
    bodies.push_back(std::move(body));
  }
  for (std::size_t j = 0; j < d.kinematic_count; ++j) {
    const SafeplanPhysicsObject& o = d.kinematics[j];
    btConvexShape* shape = makeShape(o.shape);
    auto state = std::make_unique<btDefaultMotionState>(transform(o.root_T_object));
    btRigidBody::btRigidBodyConstructionInfo info(0, state.get(), shape);
    auto body = std::make_unique<btRigidBody>(info);
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body->setActivationState(DISABLE_DEACTIVATION);
    body->setUserIndex(kSafeplanPhysicsKinematic);
    body->setUserIndex2(static_cast<int>(j));
    world.addRigidBody(body.get(), d.kinematic_filter.group, d.kinematic_filter.mask);
    kinematic_shapes.push_back(shape);
    kinematic_bodies.push_back(body.get());
    motion_states.push_back(std::move(state));
    bodies.push_back(std::move(body));
  }
  auto plane = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), f(d.floor_z));
  auto floor = std::make_unique<btCollisionObject>();
  floor->setCollisionShape(plane.get());
  floor->setUserIndex(kSafeplanPhysicsFloor);
  floor->setFriction(f(d.floor_friction));
  world.addCollisionObject(floor.get(), d.floor_filter.group, d.floor_filter.mask);
  shapes.push_back(std::move(plane));
  statics.push_back(std::move(floor));
}

void World::update(SafeplanPhysicsReadout& out) {
  robot->forwardKinematics(fk_world_to_local, fk_local_origin);
  robot->updateCollisionObjectWorldTransforms(fk_world_to_local, fk_local_origin);
  write(robot->getBaseWorldTransform(), out.body_poses[0]);
  for (int i = 0; i < robot->getNumLinks(); ++i) {
    write(robot->getLink(i).m_cachedWorldTransform, out.body_poses[i + 1]);
    out.joint_positions[i] = robot->getJointPos(i);
    out.joint_velocities[i] = robot->getJointVel(i);
  }
  for (std::size_t i = 0; i < balloon_bodies.size(); ++i) {
    write(balloon_bodies[i]->getWorldTransform(), out.balloon_poses[i]);
    const btVector3& w = balloon_bodies[i]->getAngularVelocity();
    for (int k = 0; k < 3; ++k) out.balloon_angular_velocities[3 * i + static_cast<std::size_t>(k)] = w[k];
  }
}

void World::collectContacts() {
  contact_points.clear();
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
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& pt = manifold->getContactPoint(p);
      SafeplanPhysicsContactPoint c{};
      c.body = col->m_link + 1;
      c.child = robot_first ? pt.m_index0 : pt.m_index1;
      c.other_kind = other->getUserIndex();
      c.other_index = other->getUserIndex2();
      c.other_child = robot_first ? pt.m_index1 : pt.m_index0;
      c.distance = pt.getDistance();
      c.applied_impulse = pt.getAppliedImpulse();
      contact_points.push_back(c);
    }
  }
}

const btConvexShape* World::shapeOf(const SafeplanPhysicsShapeRef& ref) const {
  const auto i = static_cast<std::size_t>(ref.index);
  switch (ref.kind) {
    case kSafeplanPhysicsStatic: return static_shapes.at(i);
    case kSafeplanPhysicsKinematic: return kinematic_shapes.at(i);
    case kSafeplanPhysicsBalloonBody: return balloon_shapes.at(i).at(static_cast<std::size_t>(ref.child));
    default: return nullptr;
  }
}

// The C interface (physics_module.hpp).

void* create(const SafeplanPhysicsWorldDesc* desc, char* error, std::size_t error_size) {
  try {
    auto w = std::make_unique<World>(*desc);
    w->build(*desc);
    return w.release();
  } catch (const std::exception& e) {
    setError(error, error_size, e.what());
  } catch (...) {
    setError(error, error_size, "unknown error building the Bullet world");
  }
  return nullptr;
}

void destroy(void* world) { delete static_cast<World*>(world); }

void resetJoints(void* world, const double* positions, SafeplanPhysicsReadout* out) {
  World& w = *static_cast<World*>(world);
  for (int i = 0; i < w.robot->getNumLinks(); ++i) {
    w.robot->setJointPos(i, f(positions[i]));
    w.robot->setJointVel(i, 0);
  }
  w.update(*out);
}

void step(void* world, const SafeplanPhysicsStepInput* in, SafeplanPhysicsReadout* out) {
  World& w = *static_cast<World*>(world);
  // Kinematic bodies move through their motion state: Bullet derives their velocity from the
  // change, so a person walking into a balloon or the arm pushes with that speed.
  for (std::size_t k = 0; k < in->move_count; ++k) {
    const SafeplanPhysicsKinematicMove& m = in->moves[k];
    w.kinematic_bodies[m.object]->getMotionState()->setWorldTransform(transform(m.root_T_object));
  }
  for (std::size_t i = 0; i < w.motors.size(); ++i) {
    w.motors[i]->setPositionTarget(f(in->target_positions[i]), f(in->position_gain));
    w.motors[i]->setVelocityTarget(f(in->target_velocities[i]), f(in->velocity_gain));
    w.robot->addJointTorque(static_cast<int>(i), f(in->joint_torques[i]));
  }
  for (std::size_t i = 0; i < w.balloon_bodies.size(); ++i) w.balloon_bodies[i]->applyTorque(vec(in->balloon_torques + 3 * i));
  w.world.stepSimulation(f(in->time_step), 0);
  w.update(*out);
  w.collectContacts();
}

std::size_t contacts(const void* world, const SafeplanPhysicsContactPoint** points) {
  const World& w = *static_cast<const World*>(world);
  *points = w.contact_points.data();
  return w.contact_points.size();
}

bool closestDistance(const void* world, std::size_t robot_primitive, const SafeplanPhysicsPose* root_T_primitive,
                     SafeplanPhysicsShapeRef other, const SafeplanPhysicsPose* root_T_other, double* distance) {
  const World& w = *static_cast<const World*>(world);
  const btConvexShape* a = w.robot_primitives.at(robot_primitive);
  const btConvexShape* b = w.shapeOf(other);
  if (!b) return false;
  const btTransform ta = transform(*root_T_primitive);
  const btTransform tb = transform(*root_T_other);
  // btGjkEpaSolver2 runs GJK on the shapes without their margins (a sphere is its centre, a
  // capsule its segment, a convex hull the hull shrunk by its margin: makeHull()) to a
  // relative accuracy of 1e-4, and EPA when those cores overlap.
  // (btGjkPairDetector stops at a relative 1e-3: over a metre, a millimetre too long.)
  btGjkEpaSolver2::sResults r;
  if (btGjkEpaSolver2::Distance(a, ta, b, tb, btVector3(1, 0, 0), r)) {
    *distance = static_cast<double>(r.distance) - a->getMargin() - b->getMargin();
    return true;
  }
  if (btGjkEpaSolver2::Penetration(a, ta, b, tb, btVector3(1, 0, 0), r)) {
    *distance = static_cast<double>(r.distance);  // negative: the depth, margins included
    return true;
  }
  return false;
}

const SafeplanPhysicsModule kModule{kPhysicsModuleVersion, &create, &destroy, &resetJoints, &step, &contacts, &closestDistance};

}  // namespace

extern "C" __attribute__((visibility("default"))) const SafeplanPhysicsModule* safeplan_physics_module() { return &kModule; }
