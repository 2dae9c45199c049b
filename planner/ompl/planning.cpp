#include "safeplan/ompl/planning.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <stdexcept>
#include <thread>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/MaximizeMinClearanceObjective.h>
#include <ompl/base/objectives/MechanicalWorkOptimizationObjective.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/RandomNumbers.h>

#include "safeplan/base/error.hpp"
#include "safeplan/ompl/joint_space.hpp"
#include "safeplan/ompl/motion_validator.hpp"
#include "safeplan/ompl/safety_objective.hpp"
#include "safeplan/ompl/validity_checker.hpp"

namespace safeplan {

namespace ob = ompl::base;
namespace og = ompl::geometric;

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> n = {"birrtstar",         "rrtconnect",      "rrtstar", "rrtstar-clearance",
                                             "bitrrt-clearance", "informedrrtstar", "bitstar"};
  return n;
}

std::shared_ptr<SafetyModel> makeSafetyModel(const Scenario& scenario, double alpha_clearance) {
  return makeSafetyModel(scenario, alpha_clearance, 1.0 - alpha_clearance);
}

std::shared_ptr<SafetyModel> makeSafetyModel(const Scenario& scenario, double alpha_clearance, double alpha_awareness) {
  SafetyModelOptions options;
  options.clearance.epsilon = scenario.planner.epsilon;
  options.awareness = scenario.awareness;
  options.weights.alpha_clearance = alpha_clearance;
  options.weights.alpha_awareness = alpha_awareness;
  // The scenario's own engine (built once when it was loaded), not a second one.
  return std::make_shared<SafetyModel>(checkedEngine(scenario), scenario.viewers(), options);
}

std::string invalidityReason(const SafetyModel& model, const Eigen::VectorXd& q) {
  const auto ws = model.evaluator().makeWorkspace();
  if (model.stateValid(q.data(), *ws)) return "";
  const DistanceEngine& engine = model.engine();
  const JointGroup& group = model.group();
  const auto& links = model.model().links();
  for (std::size_t j = 0; j < group.dof(); ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    if (q[e] < group.lowerLimits()[e] || q[e] > group.upperLimits()[e]) {
      return "joint '" + group.jointNames()[j] + "' is outside its limits";
    }
  }
  const DistanceModel distance_model = model.options().clearance.model;
  const auto dws = engine.makeWorkspace();
  DistanceReport r;
  engine.evaluate(q.data(), distance_model, *dws, r);
  if (r.in_collision) {
    const auto obstacle = static_cast<std::size_t>(r.closest_obstacle);
    const double exact = engine.pairDistance(q.data(), r.closest_link_slot.index(), obstacle, DistanceModel::Exact, *dws);
    std::string what = "link '" + engine.linkName(r.closest_link_slot) + "' touches '" +
                       engine.obstacles()[obstacle].name + "' in the planner's " + distanceModelName(distance_model) +
                       " model";
    if (distance_model == DistanceModel::Spheres) {
      what += " (conservative by up to its tolerance, " + std::to_string(engine.sphereTolerance()) +
              " m); the exact distance is " + std::to_string(exact) + " m: keep it at least the tolerance clear";
    }
    return what;
  }
  if (r.self_collision) {
    return "self-collision between '" + links[static_cast<std::size_t>(r.self_collision_pair.first)].name + "' and '" +
           links[static_cast<std::size_t>(r.self_collision_pair.second)].name + "'";
  }
  return "the planner's model finds it invalid";
}

std::vector<Eigen::VectorXd> goalConfigurations(const Scenario& scenario, const SafetyModel& model, int count,
                                                std::uint64_t seed) {
  if (scenario.goal.kind != GoalSpec::Kind::Pose) {
    if (const std::string why = invalidityReason(model, scenario.goal.joints); !why.empty()) {
      scenario.goal_location.fail("the goal configuration is not free for the planner: " + why);
    }
    return {scenario.goal.joints};
  }
  // §5: goal trees rooted at different IK solutions. Solutions closer than this to one
  // already kept would root nearly the same tree.
  constexpr double kDistinct = 0.3;  // [rad], joint-space distance
  GroupKinematics fk(model.model(), model.group(), scenario.reference);
  const auto ws = model.evaluator().makeWorkspace();
  std::vector<Eigen::VectorXd> goals;
  bool reachable = false;
  for (int attempt = 0; attempt < 6 * std::max(1, count) && static_cast<int>(goals.size()) < count; ++attempt) {
    IkOptions ik;
    ik.seed = seed * 7919 + static_cast<std::uint64_t>(attempt);
    ik.restarts = 10;
    // The first search starts from the start configuration: the nearest solution, usually.
    const auto q = solveIk(scenario.goal.pose, fk, attempt == 0 ? scenario.start.data() : nullptr, ik);
    if (!q) continue;
    reachable = true;
    if (!model.stateValid(q->data(), *ws)) continue;
    const bool distinct = std::all_of(goals.begin(), goals.end(), [&](const Eigen::VectorXd& g) { return (g - *q).norm() > kDistinct; });
    if (distinct) goals.push_back(*q);
  }
  if (goals.empty()) {
    scenario.goal_location.fail(reachable ? "every configuration found that reaches the goal pose is invalid for the planner's model"
                                          : "no configuration of the group reaches the goal pose within its tolerances");
  }
  return goals;
}

namespace {

PlanSettings resolve(const Scenario& scenario, const PlanRequest& request) {
  const auto& names = plannerNames();
  if (std::find(names.begin(), names.end(), request.planner) == names.end()) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw SettingError("planner", "unknown planner '" + request.planner + "' (expected one of " + known + ")");
  }
  PlanSettings s;
  s.planner = request.planner;
  s.time = request.time.value_or(scenario.planner.time);
  if (!(s.time > 0.0)) throw SettingError("time", "expected a positive number of seconds");
  s.iterations = request.iterations;
  if (request.threads && *request.threads < 0) throw SettingError("threads", "expected 0 (one per core) or a positive count");
  const int threads = request.threads.value_or(scenario.planner.threads);
  s.threads = threads > 0 ? static_cast<unsigned int>(threads) : std::max(1u, std::thread::hardware_concurrency());
  if (request.alpha_clearance) {
    s.alpha_clearance = *request.alpha_clearance;
    s.alpha_awareness = request.alpha_awareness.value_or(1.0 - s.alpha_clearance);
  } else if (request.alpha_awareness) {
    throw SettingError("alpha", "alpha_2 given without alpha_1");
  } else {
    s.alpha_clearance = scenario.planner.alpha_clearance;
    s.alpha_awareness = scenario.planner.alpha_awareness;
  }
  // §4.1: alpha_i >= 0 and alpha_1 + alpha_2 = 1.
  if (!(s.alpha_clearance >= 0.0 && s.alpha_awareness >= 0.0 && std::abs(s.alpha_clearance + s.alpha_awareness - 1.0) <= 1e-9)) {
    throw SettingError("alpha", "expected two weights A1,A2 in [0, 1] that sum to 1");
  }
  s.epsilon = scenario.planner.epsilon;
  s.seed = request.seed.value_or(scenario.planner.seed);
  if (!(request.range > 0.0)) throw SettingError("range", "expected a positive joint-space distance [rad]");
  s.range = request.range;
  for (const std::string& f : request.disabled) {
    bool* flag = s.features.flag(f);
    if (flag == nullptr) throw SettingError("disable", "unknown feature '" + f + "'");
    *flag = false;
  }
  if (request.target_clearance && !std::isfinite(*request.target_clearance)) {
    throw SettingError("target_clearance", "expected a finite distance [m]");
  }
  if (request.target_awareness && !(*request.target_awareness >= 0.0 && std::isfinite(*request.target_awareness))) {
    throw SettingError("target_awareness", "expected an angle >= 0 [rad]");
  }
  s.target_clearance = request.target_clearance;
  s.target_awareness = request.target_awareness;
  if (s.planner != "birrtstar") s.threads = 1;  // OMPL's planners here are single-threaded
  return s;
}

ob::PlannerPtr makePlanner(const PlanSettings& s, const ob::SpaceInformationPtr& si) {
  if (s.planner == "birrtstar") {
    omplx::BiRRTStarSettings b;
    b.features = s.features;
    b.range = s.range;
    b.threads = s.threads;
    b.seed = s.seed;
    b.max_iterations = s.iterations;
    b.target_clearance = s.target_clearance;
    b.target_awareness = s.target_awareness;
    return std::make_shared<omplx::BiRRTStar>(si, b);
  }
  if (s.planner == "rrtconnect") {
    auto p = std::make_shared<og::RRTConnect>(si);
    p->setRange(s.range);
    return p;
  }
  if (s.planner == "rrtstar" || s.planner == "rrtstar-clearance") {
    auto p = std::make_shared<og::RRTstar>(si);
    p->setRange(s.range);
    return p;
  }
  if (s.planner == "bitrrt-clearance") {
    auto p = std::make_shared<og::BiTRRT>(si);
    p->setRange(s.range);
    return p;
  }
  if (s.planner == "informedrrtstar") {
    auto p = std::make_shared<og::InformedRRTstar>(si);
    p->setRange(s.range);
    return p;
  }
  return std::make_shared<og::BITstar>(si);  // "bitstar": batches, no steering range
}

// BiTRRT (T-RRT) works on a cost map to minimise and accepts a motion by its mechanical
// work, the cost it climbs (exp(-work / T)); it needs a cost better than its threshold,
// +inf by default. With MaximizeMinClearanceObjective, whose costs are clearances to
// maximise, it rejects every motion (measured: no solution on the balloons scenario, 2
// states). Its fair reading of "the same clearance" is OMPL's mechanical-work objective on
// a cost map that grows as the weighted clearance shrinks: 1 / max(clearance, 1 mm).
class ReciprocalClearanceWork : public ob::MechanicalWorkOptimizationObjective {
 public:
  explicit ReciprocalClearanceWork(const ob::SpaceInformationPtr& si) : ob::MechanicalWorkOptimizationObjective(si) {
    description_ = "mechanical work on the reciprocal weighted clearance";
  }
  ob::Cost stateCost(const ob::State* s) const override {
    return ob::Cost(1.0 / std::max(si_->getStateValidityChecker()->clearance(s), 1e-3));
  }
};

ob::OptimizationObjectivePtr makeObjective(const PlanSettings& s, const ob::SpaceInformationPtr& si,
                                           const std::shared_ptr<const SafetyModel>& model) {
  if (s.planner == "birrtstar") return std::make_shared<omplx::SafetyObjective>(si, model);
  if (s.planner == "rrtstar-clearance") {
    return std::make_shared<ob::MaximizeMinClearanceObjective>(si);  // the checker's weighted clearance
  }
  if (s.planner == "bitrrt-clearance") return std::make_shared<ReciprocalClearanceWork>(si);
  // RRTConnect ignores it; the others minimise path length.
  return std::make_shared<ob::PathLengthOptimizationObjective>(si);
}

}  // namespace

PlanOutcome plan(const Scenario& scenario, const PlanRequest& request) {
  PlanOutcome out;
  out.settings = resolve(scenario, request);
  const PlanSettings& s = out.settings;
  // OMPL's planners draw from OMPL's generator; it takes a seed before its first use only.
  if (s.planner != "birrtstar") ompl::RNG::setSeed(s.seed);

  const std::shared_ptr<SafetyModel> model = makeSafetyModel(scenario, s.alpha_clearance, s.alpha_awareness);
  out.model = model;
  // The roots, by the planner's own model, before anything is planned (a root it finds
  // invalid would end the run as "no solution" after 0 iterations).
  if (const std::string why = invalidityReason(*model, scenario.start); !why.empty()) {
    scenario.start_location.fail("the start configuration is not free for the planner: " + why);
  }
  const auto goals = goalConfigurations(scenario, *model, std::max(1, request.goal_configurations), s.seed);
  const JointGroup& group = model->group();
  out.joint_names = group.jointNames();
  auto space = omplx::makeJointSpace(group);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<omplx::SafetyValidityChecker>(si, model));
  si->setMotionValidator(std::make_shared<omplx::ClearanceMotionValidator>(si, model));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space);
  omplx::copyToState(scenario.start, start.get());
  pdef->addStartState(start);
  out.settings.goal_states = goals.size();
  if (goals.size() == 1) {
    ob::ScopedState<> g(space);
    omplx::copyToState(goals.front(), g.get());
    pdef->setGoalState(g);
  } else {
    auto region = std::make_shared<ob::GoalStates>(si);
    for (const Eigen::VectorXd& q : goals) {
      ob::ScopedState<> g(space);
      omplx::copyToState(q, g.get());
      region->addState(g);
    }
    pdef->setGoal(region);
  }
  pdef->setOptimizationObjective(makeObjective(s, si, model));

  ob::PlannerPtr planner = makePlanner(s, si);
  planner->setProblemDefinition(pdef);
  planner->setup();

  // The termination condition: time, or the iteration budget (OMPL's planners evaluate the
  // condition once per iteration of their main loop; BiRRTStar counts its own iterations).
  // For the OMPL planners it also samples the timeline and notes the first solution.
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::uint64_t evaluations = 0;
  double next_sample = 0.0;
  const bool ompl_planner = s.planner != "birrtstar";
  // The planners that report intermediate solutions (RRTstar, InformedRRTstar, BITstar) keep
  // them to themselves until solve() returns; their callback tells when the first came.
  std::optional<double> reported_cost;
  pdef->setIntermediateSolutionCallback([&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost cost) {
    if (out.first_solution_time < 0.0) out.first_solution_time = elapsed();
    reported_cost = cost.value();
  });
  ob::PlannerTerminationCondition ptc([&] {
    const double t = elapsed();
    if (ompl_planner) {
      ++evaluations;
      const bool has = pdef->hasExactSolution();
      if (out.first_solution_time < 0.0 && has) out.first_solution_time = t;
      if (t >= next_sample) {
        PlanSample sample;
        sample.time = t;
        sample.solved = has || reported_cost.has_value();
        if (reported_cost) sample.ompl_cost = *reported_cost;
        else if (has) sample.ompl_cost = pdef->getSolutionPath()->cost(pdef->getOptimizationObjective()).value();
        out.timeline.push_back(sample);
        next_sample = t + 0.01;
      }
      if (s.iterations > 0 && evaluations > s.iterations) return true;
    }
    return t >= s.time;
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  out.planning_time = elapsed();
  out.solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();

  if (auto* birrt = dynamic_cast<omplx::BiRRTStar*>(planner.get())) {
    out.first_solution_time = birrt->firstSolutionTime();
    for (const omplx::ProgressSample& p : birrt->timeline()) out.timeline.push_back({p.time, p.solved, p, 0.0});
    const omplx::BiRRTStarCounters c = birrt->counters();
    omplx::forEachCounter([&](const char* name, std::uint64_t v) { out.counters[name] = v; }, c);
  } else {
    if (out.solved && out.first_solution_time < 0.0) out.first_solution_time = out.planning_time;
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    out.counters = {{"iterations", evaluations}, {"states", data.numVertices()}};
  }
  if (!out.solved) {
    out.first_solution_time = -1.0;
    return out;
  }
  const auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
  for (std::size_t i = 0; i < path->getStateCount(); ++i) out.path.push_back(omplx::toVector(path->getState(i), group.dof()));
  for (std::size_t i = 0; i + 1 < out.path.size(); ++i) out.path_length += (out.path[i + 1] - out.path[i]).norm();
  // Every planner's path scored the same way, start to goal (Eq. 7).
  const auto ws = model->evaluator().makeWorkspace();
  out.cost = model->evaluator().pathCost(out.path, *ws);
  return out;
}

}  // namespace safeplan
