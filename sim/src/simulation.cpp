#include "safeplan/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "safeplan/base/error.hpp"

namespace safeplan::sim {
namespace {

// Simulated time is computed step by step: a URDF velocity limit of 1e-300 made the plan's
// execution last forever (issue 13, item 12). The same hour as simulate --duration's cap.
constexpr double kMaxSimulatedTime = 3600.0;  // [s]

TrajectoryLimits limitsFor(const JointGroup& group, const SimulationOptions& o) {
  if (!(o.velocity_scale > 0.0 && o.velocity_scale <= 1.0)) throw SettingError("velocity_scale", "expected a share of the velocity limits in (0, 1]");
  if (!(o.acceleration_per_velocity > 0.0)) throw SettingError("acceleration_per_velocity", "expected a positive number [1/s]");
  TrajectoryLimits l;
  l.velocity = group.velocityLimits() * o.velocity_scale;
  for (Eigen::Index j = 0; j < l.velocity.size(); ++j) {
    // A joint the URDF gives no velocity limit gets a slow one rather than an unbounded one.
    if (!(l.velocity[j] > 0.0)) l.velocity[j] = 1.0 * o.velocity_scale;
  }
  l.acceleration = l.velocity * o.acceleration_per_velocity;
  return l;
}

const PlanPath& checkedPlan(const PlanPath& plan, const Scenario& sc) {
  if (plan.path.empty()) throw InputError(plan.source, 0, "path", "expected a non-empty list of waypoints");
  const double off = (plan.path.front() - sc.start).lpNorm<Eigen::Infinity>();
  if (off > 1e-4) {
    throw InputError(plan.source, 0, "path[0]",
                     "the first waypoint is not the scenario's start (" + numberText(off) + " rad away)");
  }
  return plan;
}

// The commanded trajectory; a path the trajectories cannot take (a grid beyond its bound,
// say) is the plan file's error, not a crash.
CommandedTrajectory commandedFor(const Scenario& sc, const PlanPath& plan, const SimulationOptions& o) {
  const TrajectoryOptions& t = o.trajectory;
  if (!(t.max_deviation >= 0.0 && t.max_deviation <= 1.0)) throw SettingError("max_deviation", "expected a blend deviation in [0, 1] rad");
  if (!(t.blend_margin >= 0.0 && t.blend_margin <= 1.0)) throw SettingError("blend_margin", "expected a margin in [0, 1] m");
  const TrajectoryLimits limits = limitsFor(*sc.scene.group, o);
  // Any trajectory takes at least max_j |goal_j - start_j| / v_j: refused before it is made,
  // as simulated time is capped (issue 13, item 12) and limits that small underflow.
  const std::vector<Eigen::VectorXd>& path = checkedPlan(plan, sc).path;
  const double least = ((path.back() - path.front()).cwiseAbs().array() / limits.velocity.array()).maxCoeff();
  if (!(least <= kMaxSimulatedTime)) {
    throw InputError(plan.source, 0, "path",
                     "executing the plan takes at least " + numberText(least) +
                         " s at the URDF's velocity limits; a simulation lasts at most 3600 s");
  }
  try {
    return commandedTrajectory(sc, path, limits, t);
  } catch (const std::invalid_argument& e) {
    throw InputError(plan.source, 0, "path", e.what());
  }
}

}  // namespace

Simulation::Simulation(const Scenario& scenario, const PlanPath& plan, SimulationOptions options)
    : scenario_(scenario),
      options_(options),
      commanded_(commandedFor(scenario, plan, options)),
      world_(scenario, options.physics),
      measurement_(scenario, options.distance_model) {
  if (!(options_.control_rate > 0.0) || options_.control_rate > options_.physics.physics_rate) {
    throw SettingError("control_rate", "expected a positive rate [Hz] that does not exceed the physics rate");
  }
  if (!(options_.proximity_threshold > 0.0)) throw SettingError("threshold", "expected a positive proximity threshold [m]");
  if (options_.duration >= 0.0) {
    duration_ = options_.duration;
  } else if (scenario.simulation.duration > 0.0) {
    duration_ = scenario.simulation.duration;
  } else {
    duration_ = trajectory().duration() + std::max(0.0, options_.settle_time);
  }
  if (!(duration_ <= kMaxSimulatedTime)) {
    throw InputError(plan.source, 0, "path",
                     "executing the plan takes " + numberText(trajectory().duration()) +
                         " s at the URDF's velocity limits; a simulation lasts at most 3600 s");
  }
  if (commanded_.model) plan_ws_ = commanded_.model->evaluator().makeWorkspace();
  max_balloon_displacement_.assign(scenario.simulation.balloons.size(), 0.0);
  world_.resetRobot(plan.path.front());
  record({});
}

bool Simulation::finished() const {
  return static_cast<double>(control_steps_) / options_.control_rate >= duration_ - 1e-12;
}

void Simulation::advance() {
  if (finished()) return;
  ++control_steps_;
  const double t_control = static_cast<double>(control_steps_) / options_.control_rate;
  const auto target_steps = static_cast<long long>(std::llround(t_control * options_.physics.physics_rate));
  std::map<std::pair<std::string, std::string>, double> contacts;
  while (physics_steps_ < target_steps) {
    ++physics_steps_;
    // Targets for the end of this physics step.
    trajectory().sample(static_cast<double>(physics_steps_) * world_.timeStep(), target_);
    world_.setTargets(target_.position, target_.velocity);
    world_.step();
    for (const Contact& c : world_.contacts()) contacts[{c.link, c.other}] += c.impulse;
  }
  std::vector<ContactRecord> list;
  for (const auto& [key, impulse] : contacts) list.push_back({world_.time(), key.first, key.second, impulse});
  record(std::move(list));
}

void Simulation::run() {
  while (!finished()) advance();
}

void Simulation::record(std::vector<ContactRecord> contacts) {
  StepRecord r;
  r.time = world_.time();
  r.q = world_.groupPositions();
  r.q_desired = trajectory().at(r.time).position;
  r.tracking_error = (r.q - r.q_desired).lpNorm<Eigen::Infinity>();
  r.executed_clearance = std::numeric_limits<double>::quiet_NaN();
  if (commanded_.model) {
    // The model shares the scenario's engine, whose obstacles the measurement moves to the
    // world's poses: back to the planned scene first.
    measurement_.restoreScenarioPoses();
    r.executed_clearance = commanded_.model->evaluator().stateClearance(r.q.data(), *plan_ws_);
  }
  measurement_.measure(world_, r.measurement);
  r.contacts = std::move(contacts);
  for (std::size_t b = 0; b < max_balloon_displacement_.size(); ++b) {
    max_balloon_displacement_[b] =
        std::max(max_balloon_displacement_[b], (world_.balloonCentre(b) - world_.balloonRestCentre(b)).norm());
  }
  steps_.push_back(std::move(r));
}

SimulationSummary Simulation::summary() const {
  SimulationSummary s;
  s.duration = world_.time();
  s.trajectory_duration = trajectory().duration();
  s.plan_weighted_clearance = commanded_.plan_clearance;
  s.trajectory_weighted_clearance = commanded_.curve_clearance;
  if (commanded_.model) {
    double lowest = std::numeric_limits<double>::infinity();
    for (const StepRecord& r : steps_) lowest = std::min(lowest, r.executed_clearance);
    s.executed_weighted_clearance = lowest;
  }
  s.blends = commanded_.blends;
  s.blends_reduced = commanded_.blends_reduced;
  s.blends_removed = commanded_.blends_removed;
  s.max_awareness_per_human.assign(scenario_.humans.size(), 0.0);
  s.max_awareness_per_tip.assign(scenario_.scene.group->tipLinks().size(), 0.0);
  std::map<std::pair<std::string, std::string>, ContactSummary> contacts;
  std::map<std::pair<int, int>, SelfContactSummary> self_contacts;
  const auto& links = scenario_.scene.robot->links();
  double squared = 0.0;
  std::size_t terms = 0;
  for (std::size_t k = 0; k < steps_.size(); ++k) {
    const StepRecord& r = steps_[k];
    const StepMeasurement& m = r.measurement;
    for (std::size_t c = 0; c < 4; ++c) {
      if (m.category_min[c].distance < s.min_clearance[c].distance) {
        s.min_clearance[c] = m.category_min[c];
        s.min_clearance_time[c] = r.time;
      }
    }
    if (m.weighted.distance < s.min_weighted.distance) {
      s.min_weighted = m.weighted;
      s.min_weighted_time = r.time;
    }
    for (std::size_t h = 0; h < m.awareness.size(); ++h) {
      s.max_awareness_per_human[h] = std::max(s.max_awareness_per_human[h], m.awareness[h]);
      s.max_awareness = std::max(s.max_awareness, m.awareness[h]);
    }
    for (std::size_t t = 0; t < m.tip_awareness.size(); ++t) {
      s.max_awareness_per_tip[t] = std::max(s.max_awareness_per_tip[t], m.tip_awareness[t]);
    }
    // Time near a person: the interval up to this step counts when this step is near.
    const double nearest_person = std::min({m.category_min[1].distance, m.category_min[2].distance, m.category_min[3].distance});
    if (k > 0 && nearest_person < options_.proximity_threshold) s.time_near_humans += r.time - steps_[k - 1].time;
    for (const ContactRecord& c : r.contacts) {
      auto [it, fresh] = contacts.try_emplace({c.link, c.other});
      ContactSummary& cs = it->second;
      if (fresh) {
        cs.link = c.link;
        cs.other = c.other;
        cs.first_time = c.time;
      }
      cs.last_time = c.time;
      cs.total_impulse += c.impulse;
      ++cs.steps;
    }
    for (const auto& [a, b] : m.self_contacts) {
      auto [it, fresh] = self_contacts.try_emplace({a, b});
      SelfContactSummary& sc = it->second;
      if (fresh) {
        sc.link = links[static_cast<std::size_t>(a)].name;
        sc.other = links[static_cast<std::size_t>(b)].name;
        sc.first_time = r.time;
      }
      sc.last_time = r.time;
      ++sc.steps;
    }
    squared += (r.q - r.q_desired).squaredNorm();
    terms += static_cast<std::size_t>(r.q.size());
    s.tracking_max = std::max(s.tracking_max, r.tracking_error);
  }
  s.tracking_rms = terms ? std::sqrt(squared / static_cast<double>(terms)) : 0.0;
  for (auto& [key, cs] : contacts) s.contacts.push_back(cs);
  for (auto& [key, sc] : self_contacts) s.self_contacts.push_back(sc);
  for (std::size_t b = 0; b < max_balloon_displacement_.size(); ++b) {
    s.balloons.push_back({scenario_.scene.obstacles[scenario_.simulation.balloons[b].balloon].name, max_balloon_displacement_[b],
                          (world_.balloonCentre(b) - world_.balloonRestCentre(b)).norm()});
  }
  s.goal_error = (steps_.back().q - scenario_.goal.joints).lpNorm<Eigen::Infinity>();
  s.goal_reached = s.goal_error <= options_.goal_tolerance;
  return s;
}

}  // namespace safeplan::sim
