#include "safeplan/ompl/planning.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include <time.h>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/MaximizeMinClearanceObjective.h>
#include <ompl/base/objectives/MechanicalWorkOptimizationObjective.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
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

const char* shortenerName(Shortener shortener) {
  switch (shortener) {
    case Shortener::None: return "none";
    case Shortener::SafetyPreserving: return "safe";
    case Shortener::OmplSimplifyMax: return "ompl-simplify-max";
  }
  return "safe";
}

Shortener parseShortener(const std::string& name, const std::string& field) {
  for (Shortener s : {Shortener::SafetyPreserving, Shortener::None, Shortener::OmplSimplifyMax}) {
    if (name == shortenerName(s)) return s;
  }
  throw SettingError(field, "expected safe, none or ompl-simplify-max, not '" + name + "'");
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
    std::string what = "link '" + engine.linkName(r.closest_link_slot) + "' touches '" +
                       engine.obstacles()[obstacle].name + "' in the planner's " + distanceModelName(distance_model) +
                       " model";
    // With exact_below > 0 a pair in contact was measured exactly: no tolerance to keep.
    if (distance_model == DistanceModel::Spheres && engine.options().exact_below == 0.0) {
      const double exact =
          engine.pairDistance(q.data(), r.closest_link_slot.index(), obstacle, DistanceModel::Exact, *dws);
      what += " (conservative by up to its tolerance, " + numberText(engine.sphereTolerance()) +
              " m); the exact distance is " + numberText(exact) + " m: keep it at least the tolerance clear";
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
      throw RootError(scenario.goal_location, RootError::Root::Goal, "the goal configuration is not free for the planner: " + why);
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
    ik.hold = scenario.start.data();  // with several tips (both arms), the joints that do not move the goal's tip stay at the start
    // The first search starts from the start configuration: the nearest solution, usually.
    const auto q = solveIk(scenario.goal.pose, fk, attempt == 0 ? scenario.start.data() : nullptr, ik);
    if (!q) continue;
    reachable = true;
    if (!model.stateValid(q->data(), *ws)) continue;
    const bool distinct = std::all_of(goals.begin(), goals.end(), [&](const Eigen::VectorXd& g) { return (g - *q).norm() > kDistinct; });
    if (distinct) goals.push_back(*q);
  }
  if (goals.empty()) {
    throw RootError(scenario.goal_location, RootError::Root::Goal,
                    reachable ? "every configuration found that reaches the goal pose is invalid for the planner's model"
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
  if (!allowedPlanningTime(s.time)) {
    throw SettingError("time", "expected a positive number of seconds, at most " + numberText(kLongestPlanningTime));
  }
  s.iterations = request.iterations;
  // A cap, not a crash: each instance is a thread, and creating a thousand failed under load
  // (issue 13, item 7). C-Forest gains nothing beyond the cores anyway.
  constexpr int kMaxThreads = 256;
  if (request.threads && (*request.threads < 0 || *request.threads > kMaxThreads)) {
    throw SettingError("threads", "expected 0 (one per core) or a count from 1 to 256");
  }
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
  s.sphere_tolerance = scenario.planner.sphere_tolerance;
  s.exact_below = scenario.planner.exact_below;
  s.seed = request.seed.value_or(scenario.planner.seed);
  s.shortening = request.shortening;
  if (s.shortening == Shortener::SafetyPreserving) {
    if (request.shorten_attempts < 1 || request.shorten_attempts > 1000000) {
      throw SettingError("shorten_attempts", "expected a count of candidate moves from 1 to 10^6");
    }
    s.shorten_attempts = request.shorten_attempts;
    s.shorten_time = kShorteningTimeFraction * s.time;
  }
  s.range = request.range.value_or(scenario.planner.range.value_or(omplx::kDefaultRange));
  if (!allowedSteeringStep(s.range)) throw SettingError("range", steeringStepExpected());
  for (const std::string& f : request.disabled) {
    if (f == "all") {
      for (const std::string& name : omplx::BiRRTStarFeatures::names()) *s.features.flag(name) = false;
      continue;
    }
    bool* flag = s.features.flag(f);
    if (flag == nullptr) throw SettingError("disable", "unknown feature '" + f + "'");
    *flag = false;
  }
  if (request.target_clearance && !(*request.target_clearance >= 0.0 && std::isfinite(*request.target_clearance))) {
    throw SettingError("target_clearance", "expected a finite distance >= 0 [m]");
  }
  if (request.target_awareness && !(*request.target_awareness >= 0.0 && std::isfinite(*request.target_awareness))) {
    throw SettingError("target_awareness", "expected an angle >= 0 [rad]");
  }
  s.target_clearance = request.target_clearance;
  s.target_awareness = request.target_awareness;
  if (request.reference) {
    const auto [clearance, awareness] = *request.reference;
    // Eq. 2 divides by the reference's values (floored at CostWeights' floors): any finite
    // clearance will do, a deviation is an angle >= 0.
    if (!std::isfinite(clearance) || !(awareness >= 0.0 && std::isfinite(awareness))) {
      throw SettingError("reference", "expected a finite weighted clearance [m] and a deviation >= 0 [rad]");
    }
  }
  s.reference = request.reference;
  if (s.planner != "birrtstar") s.threads = 1;  // OMPL's planners here are single-threaded
  return s;
}

// A 32-bit seed for OMPL's generators from the plan's seed and a stream number: the
// generator of stream k is the same in every plan with this seed, whatever ran before.
std::uint32_t streamSeed(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32), 0x5afe9u};
  std::uint32_t out = 0;
  seq.generate(&out, &out + 1);
  return out;
}

// The joint space's sampler with its generator seeded by the plan (StateSampler::rng_ is
// protected for this): OMPL would seed it from its process-wide sequence, which goes on
// from plan to plan in one process.
class SeededStateSampler : public ob::RealVectorStateSampler {
 public:
  SeededStateSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// OMPL's PathSimplifier with its generator seeded by the plan (rng_ is protected), for the
// same reason as the samplers'.
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint64_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(streamSeed(seed, 1u << 21));
  }
};

// What the intermediate-solution callback needs from RRTstar's family: RRTstar reports its
// solution without its start and goal states (from the goal's parent back to the start's
// child), and with several goal states the goal it reached is known only to the planner.
class ReachedGoal {
 public:
  virtual ~ReachedGoal() = default;
  /// The goal state of the planner's current solution; null before one.
  virtual const ob::State* reachedGoal() const = 0;
};

// RRTstar (or InformedRRTstar) with its goal-bias generator seeded by the plan, and the
// reached goal visible to the callback (both protected members of RRTstar).
template <class P>
class SeededRRTstar : public P, public ReachedGoal {
 public:
  SeededRRTstar(const ob::SpaceInformationPtr& si, std::uint64_t seed) : P(si) {
    this->rng_.setLocalSeed(streamSeed(seed, 1u << 20));
  }
  const ob::State* reachedGoal() const override {
    return this->bestGoalMotion_ != nullptr ? this->bestGoalMotion_->state : nullptr;
  }
};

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
    if (s.reference) b.reference = Cost::of(s.reference->first, s.reference->second);
    return std::make_shared<omplx::BiRRTStar>(si, b);
  }
  if (s.planner == "rrtconnect") {
    auto p = std::make_shared<og::RRTConnect>(si);
    p->setRange(s.range);
    return p;
  }
  if (s.planner == "rrtstar" || s.planner == "rrtstar-clearance") {
    auto p = std::make_shared<SeededRRTstar<og::RRTstar>>(si, s.seed);
    p->setRange(s.range);
    return p;
  }
  if (s.planner == "bitrrt-clearance") {
    auto p = std::make_shared<og::BiTRRT>(si);
    p->setRange(s.range);
    return p;
  }
  if (s.planner == "informedrrtstar") {
    auto p = std::make_shared<SeededRRTstar<og::InformedRRTstar>>(si, s.seed);
    p->setRange(s.range);
    return p;
  }
  // "bitstar": batches, no steering range. Named as OMPL names its default (k-nearest) form:
  // under the name "BITstar" it renames itself with a two-line warning on every plan (issue
  // 13, item 18).
  return std::make_shared<og::BITstar>(si, "kBITstar");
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

namespace {

double processCpuTime() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// A solution an OMPL planner reported during solve(): its states copied as given (in the
// callback, which must stay cheap: the planner's clock is running), scored afterwards.
struct Reported {
  double time = 0.0;
  double ompl_cost = 0.0;
  std::vector<Eigen::VectorXd> states;
  std::optional<Eigen::VectorXd> goal;  // RRTstar's family: the goal state it reached
};

// The reported states as a path from the start to a goal. RRTstar's family reports its path
// from the goal's parent back to the start's child; BITstar from the goal to the start.
std::vector<Eigen::VectorXd> normalisedPath(const Reported& r, const Eigen::VectorXd& start) {
  std::vector<Eigen::VectorXd> path;
  if (r.goal) {
    path.push_back(start);
    path.insert(path.end(), r.states.rbegin(), r.states.rend());
    path.push_back(*r.goal);
    return path;
  }
  path = r.states;
  if (!path.empty() && path.back() == start && path.front() != start) std::reverse(path.begin(), path.end());
  if (path.empty() || path.front() != start) path.insert(path.begin(), start);
  return path;
}

// Eq. 7 of many paths that share most of their segments (successive solutions of one
// planner): each distinct segment is costed once.
class PathScorer {
 public:
  explicit PathScorer(const SafetyModel& model) : model_(model), ws_(model.evaluator().makeWorkspace()) {}
  Cost cost(const std::vector<Eigen::VectorXd>& path) {
    Cost total = Cost::identity();
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      std::vector<double> key(path[i].data(), path[i].data() + path[i].size());
      key.insert(key.end(), path[i + 1].data(), path[i + 1].data() + path[i + 1].size());
      auto it = cache_.find(key);
      if (it == cache_.end()) {
        it = cache_.emplace(std::move(key), model_.evaluator().segmentCost(path[i].data(), path[i + 1].data(), *ws_)).first;
      }
      if (it->second.valid) total = extend(total, it->second.cost);  // as pathCost() folds them
    }
    return total;
  }

 private:
  const SafetyModel& model_;
  std::unique_ptr<CostWorkspace> ws_;
  std::map<std::vector<double>, SegmentCost> cache_;
};

}  // namespace

PlanOutcome plan(const Scenario& scenario, const PlanRequest& request) {
  PlanOutcome out;
  out.settings = resolve(scenario, request);
  const PlanSettings& s = out.settings;
  // OMPL's process-wide seed sequence takes a seed before its first generator only; once per
  // process, from the first plan. What depends on it is listed at plan() (planning.hpp).
  static std::once_flag ompl_seeded;
  std::call_once(ompl_seeded, [&] { ompl::RNG::setSeed(static_cast<std::uint32_t>(std::max<std::uint64_t>(1, s.seed))); });

  const std::shared_ptr<SafetyModel> model = makeSafetyModel(scenario, s.alpha_clearance, s.alpha_awareness);
  out.model = model;
  // The roots, by the planner's own model, before anything is planned (a root it finds
  // invalid would end the run as "no solution" after 0 iterations).
  if (const std::string why = invalidityReason(*model, scenario.start); !why.empty()) {
    throw RootError(scenario.start_location, RootError::Root::Start, "the start configuration is not free for the planner: " + why);
  }
  const auto goals = goalConfigurations(scenario, *model, std::max(1, request.goal_configurations), s.seed);
  const JointGroup& group = model->group();
  out.joint_names = group.jointNames();
  auto space = omplx::makeJointSpace(group);
  // Every state sampler OMPL's planners allocate, seeded from (seed, how many were allocated
  // before it in this plan): the same samplers in every plan with this seed.
  space->setStateSamplerAllocator([seed = s.seed, count = std::make_shared<std::uint64_t>(0)](const ob::StateSpace* sp) {
    return std::make_shared<SeededStateSampler>(sp, streamSeed(seed, (*count)++));
  });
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
  const std::size_t dof = group.dof();
  // The planners that report intermediate solutions (RRTstar, InformedRRTstar, BITstar) keep
  // them to themselves until solve() returns; their callback tells when each came, and
  // copies its states to be scored after solve().
  std::vector<Reported> reported;
  pdef->setIntermediateSolutionCallback([&](const ob::Planner* p, const std::vector<const ob::State*>& states,
                                            const ob::Cost cost) {
    const double t = elapsed();
    if (out.first_solution_time < 0.0) out.first_solution_time = t;
    Reported r;
    r.time = t;
    r.ompl_cost = cost.value();
    r.states.reserve(states.size());
    for (const ob::State* st : states) r.states.push_back(omplx::toVector(st, dof));
    if (const auto* rrt = dynamic_cast<const ReachedGoal*>(p); rrt != nullptr && rrt->reachedGoal() != nullptr) {
      r.goal = omplx::toVector(rrt->reachedGoal(), dof);
    }
    reported.push_back(std::move(r));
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
        sample.solved = has || !reported.empty();
        if (!reported.empty()) sample.ompl_cost = reported.back().ompl_cost;
        else if (has) sample.ompl_cost = pdef->getSolutionPath()->cost(pdef->getOptimizationObjective()).value();
        out.timeline.push_back(sample);
        next_sample = t + 0.01;
      }
      if (s.iterations > 0 && evaluations > s.iterations) return true;
    }
    return t >= s.time;
  });
  const double cpu0 = processCpuTime();
  const ob::PlannerStatus status = planner->solve(ptc);
  out.cpu_time = processCpuTime() - cpu0;
  out.planning_time = elapsed();
  out.solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();

  if (out.solved) {
    const auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
    for (std::size_t i = 0; i < path->getStateCount(); ++i) out.path.push_back(omplx::toVector(path->getState(i), dof));
    // Every planner's path scored the same way, start to goal (Eq. 7), and from the goal.
    const auto ws = model->evaluator().makeWorkspace();
    out.cost = model->evaluator().pathCost(out.path, *ws);
    if (s.shortening != Shortener::None && out.cost.valid) {
      const auto t_shorten = std::chrono::steady_clock::now();
      Shortening done;
      done.by = s.shortening;
      done.raw_path = out.path;
      done.raw_cost = out.cost;
      done.raw_path_length = jointSpaceLength(done.raw_path);
      if (s.shortening == Shortener::SafetyPreserving) {
        ShorteningOptions options;
        options.attempts = s.shorten_attempts;
        options.time = s.shorten_time;
        options.seed = s.seed;
        ShorteningResult r = shortenPath(out.path, out.cost, model->evaluator(), *ws, options);
        done.attempts = r.attempts;
        done.accepted = r.accepted;
        done.improving = r.improving;
        done.clock_ended = r.clock_ended;
        out.path = std::move(r.path);
        out.cost = std::move(r.cost);
      } else {
        og::PathGeometric simplified(*path);
        SeededSimplifier(si, s.seed).simplifyMax(simplified);
        out.path.clear();
        for (std::size_t i = 0; i < simplified.getStateCount(); ++i) out.path.push_back(omplx::toVector(simplified.getState(i), dof));
        out.cost = model->evaluator().pathCost(out.path, *ws);
      }
      done.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_shorten).count();
      out.shortening = std::move(done);
    }
    out.path_length = jointSpaceLength(out.path);
    out.cost_from_goal = costFromGoal(out.cost);
    out.profile = costProfile(*model, out.path, scenario.awareness.resolution);  // Fig. 16
  }

  if (auto* birrt = dynamic_cast<omplx::BiRRTStar*>(planner.get())) {
    out.first_solution_time = birrt->firstSolutionTime();
    for (const omplx::ProgressSample& p : birrt->timeline()) {
      PlanSample sample{p.time, p.solved, p, 0.0, std::nullopt, std::nullopt};
      if (p.solved) {
        sample.best = p.best;
        sample.g_score = p.g_score;  // against settings.reference, or the first solution's cost
      }
      out.timeline.push_back(sample);
    }
    const omplx::BiRRTStarCounters c = birrt->counters();
    omplx::forEachCounter([&](const char* name, std::uint64_t v) { out.counters[name] = v; }, c);
  } else {
    if (out.solved && out.first_solution_time < 0.0) out.first_solution_time = out.planning_time;
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    out.counters = {{"iterations", evaluations}, {"states", data.numVertices()}};

    // The timeline in the bi-objective cost: a sample at each reported solution besides the
    // periodic ones, and one at the end with the path solve() returned; each sample's best
    // is the planner's current solution (see PlanSample).
    PathScorer scorer(*model);
    std::vector<Cost> reported_cost;
    for (const Reported& r : reported) reported_cost.push_back(scorer.cost(normalisedPath(r, scenario.start)));
    std::vector<PlanSample> merged;
    std::size_t next = 0;  // the first report not merged yet
    auto mergeReportsUpTo = [&](double t) {
      for (; next < reported.size() && reported[next].time <= t; ++next) {
        PlanSample r;
        r.time = reported[next].time;
        r.solved = true;
        r.ompl_cost = reported[next].ompl_cost;
        merged.push_back(r);
      }
    };
    for (const PlanSample& p : out.timeline) {
      mergeReportsUpTo(p.time);
      merged.push_back(p);
    }
    mergeReportsUpTo(out.planning_time);
    PlanSample last;
    last.time = out.planning_time;
    last.solved = out.solved;
    if (out.solved) last.ompl_cost = pdef->getSolutionPath()->cost(pdef->getOptimizationObjective()).value();
    merged.push_back(last);
    // Times unique and increasing (a periodic sample and a report at the same instant: one).
    out.timeline.clear();
    for (PlanSample& p : merged) {
      if (!out.timeline.empty() && p.time <= out.timeline.back().time) out.timeline.pop_back();
      out.timeline.push_back(p);
    }
    // The planner's own path, before any shortening: the timeline is the planner's.
    const Cost returned = out.shortening ? out.shortening->raw_cost.total : out.cost.total;
    const std::optional<Cost> first =
        !reported_cost.empty() ? std::optional<Cost>(reported_cost.front())
                               : (out.solved ? std::optional<Cost>(returned) : std::nullopt);
    const std::optional<Cost> reference = s.reference ? std::optional<Cost>(Cost::of(s.reference->first, s.reference->second)) : first;
    std::size_t current = 0;  // reports up to the sample's time
    for (std::size_t i = 0; i < out.timeline.size(); ++i) {
      PlanSample& p = out.timeline[i];
      while (current < reported.size() && reported[current].time <= p.time) ++current;
      if (!p.solved) continue;
      const bool at_end = i + 1 == out.timeline.size();
      // At the end, the path returned; before, the latest report, or (a planner that adds
      // its solution without reporting it) the path it returned.
      p.best = !at_end && current > 0 ? reported_cost[current - 1] : returned;
      if (p.best->empty()) {  // no segment: nothing to compare
        p.best.reset();
        continue;
      }
      if (reference) p.g_score = g(*p.best, *reference, model->weights());
    }
  }
  if (!out.solved) out.first_solution_time = -1.0;
  return out;
}

}  // namespace safeplan
