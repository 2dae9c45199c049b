#include "safeplan/sim/measurement.hpp"

#include <algorithm>

#include "safeplan/safety/awareness.hpp"
#include "safeplan/humans/awareness.hpp"

namespace safeplan::sim {

Measurement::Measurement(const Scenario& scenario, DistanceModel model)
    : scenario_(scenario), model_(model), engine_(checkedEngine(scenario)) {
  for (const Obstacle& o : engine_->obstacles()) scenario_poses_.push_back(o.root_T_obstacle);
  poses_ = scenario_poses_;
  ws_ = engine_->makeWorkspace();
  const auto& links = scenario.scene.robot->links();
  for (const int l : engine_->linkSlots()) {
    const auto& prims = links[static_cast<std::size_t>(l)].collisions;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : prims) c += p.link_T_shape.translation();
    c /= static_cast<double>(prims.size());
    double r = 0.0;
    for (const auto& p : prims) r = std::max(r, (p.link_T_shape.translation() - c).norm() + p.shape.boundingRadius());
    slot_centre_.push_back(c);
    slot_radius_.push_back(r);
  }
  for (const Obstacle& o : engine_->obstacles()) obstacle_radius_.push_back(o.shape.boundingRadius());
}

Measurement::~Measurement() { engine_->setObstaclePoses(scenario_poses_); }

void Measurement::restoreScenarioPoses() const { engine_->setObstaclePoses(scenario_poses_); }

void Measurement::moveObstacles(const PhysicsWorld& world) const {
  const auto& obstacles = world.obstacles();  // Scenario::allObstacles() order, as the engine's
  for (std::size_t o = 0; o < obstacles.size(); ++o) poses_[o] = obstacles[o].root_T_obstacle;
  engine_->setObstaclePoses(poses_);
}

const std::vector<int>& Measurement::linkSlots() const { return engine_->linkSlots(); }

double Measurement::pair(const PhysicsWorld& world, std::size_t slot, std::size_t obstacle) const {
  const Eigen::Isometry3d& root_T_link = world.linkPoses()[static_cast<std::size_t>(engine_->linkSlots()[slot])];
  return engine_->pairDistanceAt(root_T_link, slot, obstacle, model_, *ws_);  // after moveObstacles()
}

std::vector<double> Measurement::allPairDistances(const PhysicsWorld& world) const {
  const std::size_t n_obs = engine_->obstacles().size();
  std::vector<double> out(engine_->linkSlots().size() * n_obs);
  moveObstacles(world);
  for (std::size_t s = 0; s < engine_->linkSlots().size(); ++s) {
    for (std::size_t o = 0; o < n_obs; ++o) out[s * n_obs + o] = pair(world, s, o);
  }
  return out;
}

void Measurement::measure(const PhysicsWorld& world, StepMeasurement& out) const {
  const auto& obstacles = world.obstacles();
  const std::size_t n_obs = obstacles.size();
  const auto& slots = engine_->linkSlots();
  moveObstacles(world);
  // The spheres model may come out smaller than the exact distance by its tolerance.
  const double slack = model_ == DistanceModel::Spheres ? engine_->sphereTolerance() : 0.0;
  order_.clear();
  for (std::size_t s = 0; s < slots.size(); ++s) {
    const Eigen::Vector3d c = world.linkPoses()[static_cast<std::size_t>(slots[s])] * slot_centre_[s];
    for (std::size_t o = 0; o < n_obs; ++o) {
      const double bound =
          (c - obstacles[o].root_T_obstacle.translation()).norm() - slot_radius_[s] - obstacle_radius_[o] - slack;
      order_.emplace_back(bound, s * n_obs + o);
    }
  }
  // Nearest bounds first, so the minima fall early and most far pairs are skipped.
  std::sort(order_.begin(), order_.end());
  out.category_min.fill(PairDistance{});
  out.weighted = PairDistance{};
  for (const auto& [bound, index] : order_) {
    const std::size_t s = index / n_obs, o = index % n_obs;
    const Obstacle& ob = obstacles[o];
    PairDistance& cat = out.category_min[static_cast<std::size_t>(ob.category)];
    const bool may_matter = bound <= 0.0 || bound < cat.distance || ob.weight * bound < out.weighted.distance;
    if (!may_matter) continue;
    const double d = pair(world, s, o);
    const int link = slots[s];
    if (d < cat.distance) cat = {d, link, static_cast<int>(o)};
    if (ob.weight * d < out.weighted.distance) out.weighted = {ob.weight * d, link, static_cast<int>(o)};
  }
  // Self-contacts at the simulated joint positions (the links' poses are the kinematic
  // model's at them); the pairs themselves only when there is one (that allocates).
  const Eigen::VectorXd q = world.groupPositions();
  out.self_contacts.clear();
  if (engine_->selfCollision(q.data(), *ws_)) out.self_contacts = engine_->selfCollidingPairs(q.data(), *ws_);
  // Awareness: each person's current gaze against every tip of the group.
  const auto& people = world.humans();
  const std::vector<int>& tips = scenario_.scene.group->tipLinkIndices();
  out.awareness.assign(people.size(), 0.0);
  out.tip_awareness.assign(tips.size(), 0.0);
  for (std::size_t h = 0; h < people.size(); ++h) {
    const Viewer viewer = humans::viewerOf(people[h]);
    for (std::size_t t = 0; t < tips.size(); ++t) {
      const Eigen::Vector3d ee = world.linkPoses()[static_cast<std::size_t>(tips[t])].translation();
      const double deviation = gazeDeviation(viewer, ee, scenario_.awareness.threshold);
      out.awareness[h] = std::max(out.awareness[h], deviation);
      out.tip_awareness[t] = std::max(out.tip_awareness[t], deviation);
    }
  }
}

}  // namespace safeplan::sim
