#pragma once
// Helpers of the planner tests: an independent dense validity check of a path, and random
// planning problems built from a shipped scenario.
#include <fcl/fcl.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fcl_support.hpp"
#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/ompl/planning.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "test_support.hpp"

namespace safeplan::test {

/// The first contact found along a path, checked independently of the planner's distance
/// engine: every link primitive of the group's moving links against every obstacle with
/// fcl::collide on the exact shapes, and the self pairs (engine.selfCollision, decided by
/// FCL), at states so dense that the end effector moves at most `step` [m] between two of
/// them. Every point of Baxter's right arm lies within 1.5 m of every right-arm joint axis
/// (s0 to the gripper tip is about 1.1 m), so |dq|_1 * 1.5 m bounds the travel.
struct DenseCheck {
  bool valid = true;
  std::string what;
  std::size_t states = 0;
};

inline DenseCheck denseCheck(const Scenario& scenario, const std::vector<Eigen::VectorXd>& path, double step = 1e-3) {
  const RobotModel& model = *scenario.scene.robot;
  const JointGroup& group = *scenario.scene.group;
  DistanceEngineOptions options;
  options.reference = scenario.reference;
  const std::vector<Obstacle> obstacles = scenario.allObstacles();
  const DistanceEngine engine(model, group, obstacles, scenario.scene.self_collision_exemptions, options);
  auto ws = engine.makeWorkspace();
  GroupKinematics fk(model, group, scenario.reference);
  std::vector<fcl::CollisionObjectd> obstacle_objects;
  for (const Obstacle& o : obstacles) obstacle_objects.emplace_back(fclGeometry(o.shape), o.root_T_obstacle);
  // A pair whose bounding spheres are apart cannot touch; FCL decides the others.
  auto apart = [](const Eigen::Vector3d& a, double ra, const Eigen::Vector3d& b, double rb) {
    return (a - b).squaredNorm() > (ra + rb) * (ra + rb);
  };
  struct Prim {
    int link;
    Eigen::Isometry3d link_T_shape;
    fcl::CollisionObjectd object;
    double radius;
  };
  std::vector<Prim> prims;
  for (int li : group.movingLinks()) {
    for (const CollisionPrimitive& p : model.links()[static_cast<std::size_t>(li)].collisions) {
      prims.push_back({li, p.link_T_shape, fcl::CollisionObjectd(fclGeometry(p.shape)), p.shape.boundingRadius()});
    }
  }
  DenseCheck out;
  auto check = [&](const Eigen::VectorXd& q) {
    ++out.states;
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      if (q[j] < group.lowerLimits()[j] - 1e-12 || q[j] > group.upperLimits()[j] + 1e-12) {
        out.what = "joint " + group.jointNames()[static_cast<std::size_t>(j)] + " outside its limits";
        return false;
      }
    }
    fk.setConfiguration(q.data());
    for (Prim& p : prims) {
      const Eigen::Isometry3d pose = fk.rootTLink(p.link) * p.link_T_shape;
      p.object.setTransform(pose);
      p.object.computeAABB();
      for (std::size_t o = 0; o < obstacle_objects.size(); ++o) {
        if (apart(pose.translation(), p.radius, obstacles[o].root_T_obstacle.translation(),
                  obstacles[o].shape.boundingRadius())) {
          continue;
        }
        fcl::CollisionRequestd request;
        fcl::CollisionResultd result;
        if (fcl::collide(&p.object, &obstacle_objects[o], request, result) > 0) {
          out.what = model.links()[static_cast<std::size_t>(p.link)].name + " touches " + obstacles[o].name;
          return false;
        }
      }
    }
    std::pair<int, int> pair;
    if (engine.selfCollision(q.data(), *ws, &pair)) {
      out.what = "self-collision " + model.links()[static_cast<std::size_t>(pair.first)].name + " / " +
                 model.links()[static_cast<std::size_t>(pair.second)].name;
      return false;
    }
    return true;
  };
  for (std::size_t i = 0; i + 1 < path.size() && out.valid; ++i) {
    const Eigen::VectorXd& a = path[i];
    const Eigen::VectorXd& b = path[i + 1];
    const double travel = (b - a).lpNorm<1>() * 1.5;
    const int n = std::max(1, static_cast<int>(std::ceil(travel / step)));
    for (int k = 0; k <= n && out.valid; ++k) {
      if (!check(a + (b - a) * (static_cast<double>(k) / n))) {
        out.valid = false;
        out.what = "segment " + std::to_string(i) + ": " + out.what;
      }
    }
  }
  return out;
}

/// A random problem in the balloons scenario's world with its people and balloons replaced
/// by `boxes` random boxes, and a random valid start and goal at least 1.5 rad apart.
inline Scenario randomScene(std::uint64_t seed, int boxes = 6) {
  Scenario sc = loadScenario(sourcePath("scenarios/balloons.yaml"));
  sc.humans.clear();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> edge(0.05, 0.25);
  sc.scene.obstacles.clear();
  for (int i = 0; i < boxes; ++i) {
    Obstacle o;
    o.name = "box_" + std::to_string(i);
    o.shape = Shape::box(Eigen::Vector3d(edge(rng), edge(rng), edge(rng)));
    o.root_T_obstacle = randomPose(rng, Eigen::Vector3d(0.2, -1.2, -0.4), Eigen::Vector3d(1.1, 0.0, 0.7));
    sc.scene.obstacles.push_back(o);
  }
  rebuildEngine(sc);
  const auto model = makeSafetyModel(sc, 0.7);
  const auto ws = model->evaluator().makeWorkspace();
  auto valid = [&](const Eigen::VectorXd& q) { return model->stateValid(q.data(), *ws); };
  const JointGroup& group = *sc.scene.group;
  do {
    sc.start = randomConfiguration(group, rng);
  } while (!valid(sc.start));
  do {
    sc.goal.joints = randomConfiguration(group, rng);
  } while (!valid(sc.goal.joints) || (sc.goal.joints - sc.start).norm() < 1.5);
  sc.goal.kind = GoalSpec::Kind::Joints;
  for (std::size_t j = 0; j < group.dof(); ++j) sc.reference[group.modelJointIndices()[j]] = sc.start[static_cast<Eigen::Index>(j)];
  rebuildEngine(sc);
  return sc;
}

}  // namespace safeplan::test
