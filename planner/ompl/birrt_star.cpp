#include "safeplan/ompl/birrt_star.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <stdexcept>
#include <thread>

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include "birrt_instance.hpp"
#include "safeplan/ompl/joint_space.hpp"
#include "safeplan/ompl/safety_objective.hpp"
#include "solution_board.hpp"

namespace safeplan::omplx {

namespace {
struct FeatureEntry {
  const char* name;
  bool BiRRTStarFeatures::*flag;
};
// §5.1's heuristics, in the paper's order.
constexpr FeatureEntry kFeatures[] = {
    {"rejection", &BiRRTStarFeatures::rejection}, {"fast_estimation", &BiRRTStarFeatures::fast_estimation},
    {"local_biasing", &BiRRTStarFeatures::local_biasing}, {"anytime", &BiRRTStarFeatures::anytime},
    {"layer2", &BiRRTStarFeatures::layer2}, {"cforest", &BiRRTStarFeatures::cforest},
    {"pruning", &BiRRTStarFeatures::pruning}};
}  // namespace

const std::vector<std::string>& BiRRTStarFeatures::names() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> out;
    for (const FeatureEntry& f : kFeatures) out.emplace_back(f.name);
    return out;
  }();
  return n;
}

bool* BiRRTStarFeatures::flag(const std::string& name) {
  for (const FeatureEntry& f : kFeatures) {
    if (name == f.name) return &(this->*f.flag);
  }
  return nullptr;
}

bool BiRRTStarFeatures::value(const std::string& name) const {
  for (const FeatureEntry& f : kFeatures) {
    if (name == f.name) return this->*f.flag;
  }
  throw std::invalid_argument("unknown BiRRTStar feature '" + name + "'");
}

BiRRTStar::BiRRTStar(const ompl::base::SpaceInformationPtr& si, BiRRTStarSettings settings)
    : ompl::base::Planner(si, "BiRRTStar"), settings_(std::move(settings)) {
  specs_.optimizingPaths = true;
  specs_.multithreaded = true;
  specs_.approximateSolutions = false;
  specs_.directed = false;
  // Every setting by name, for OMPL's benchmarking and configuration tools.
  for (const std::string& name : BiRRTStarFeatures::names()) {
    params().declareParam<bool>(
        name, [this, name](bool v) { *settings_.features.flag(name) = v; },
        [this, name] { return settings_.features.value(name); });
  }
  params().declareParam<double>("range", [this](double v) { settings_.range = v; }, [this] { return settings_.range; });
  params().declareParam<unsigned int>("threads", [this](unsigned int v) { settings_.threads = v; },
                                      [this] { return settings_.threads; });
  params().declareParam<double>("local_bias_probability", [this](double v) { settings_.local_bias_probability = v; },
                                [this] { return settings_.local_bias_probability; });
}

BiRRTStar::~BiRRTStar() = default;

void BiRRTStar::setup() {
  ompl::base::Planner::setup();
  if (!(settings_.range > 0.0)) throw ompl::Exception(getName(), "range must be positive");
  if (!(settings_.local_bias_probability >= 0.0 && settings_.local_bias_probability <= 1.0)) {
    throw ompl::Exception(getName(), "local_bias_probability must be within [0, 1]");
  }
}

void BiRRTStar::clear() {
  ompl::base::Planner::clear();
  instances_.clear();
  board_.reset();
}

ompl::base::PlannerStatus BiRRTStar::solve(const ompl::base::PlannerTerminationCondition& ptc) {
  if (!isSetup()) setup();
  checkValidity();
  const auto* objective = dynamic_cast<const SafetyObjective*>(pdef_->getOptimizationObjective().get());
  if (objective == nullptr) {
    throw ompl::Exception(getName(), "the problem's optimization objective must be a safeplan::omplx::SafetyObjective");
  }
  if (objective->model().group().dof() != si_->getStateDimension()) {
    throw ompl::Exception(getName(), "the objective's joint group does not match the state space");
  }
  std::vector<const ompl::base::State*> starts;
  for (unsigned int i = 0; i < pdef_->getStartStateCount(); ++i) starts.push_back(pdef_->getStartState(i));
  if (starts.empty()) return ompl::base::PlannerStatus::INVALID_START;
  // The goal: every state a sampleable goal region can give (one for a single goal state,
  // all of them for ompl::base::GoalStates, e.g. several IK solutions of a pose goal), each
  // the root of a goal tree.
  const auto* region = dynamic_cast<const ompl::base::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (region == nullptr) return ompl::base::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  std::vector<ompl::base::State*> goal_storage;
  const unsigned int goal_count = std::min(region->maxSampleCount(), 64u);
  for (unsigned int i = 0; i < goal_count; ++i) {
    goal_storage.push_back(si_->allocState());
    region->sampleGoal(goal_storage.back());
  }
  const std::vector<const ompl::base::State*> goals(goal_storage.begin(), goal_storage.end());

  const unsigned int n = settings_.threads > 0 ? settings_.threads : std::max(1u, std::thread::hardware_concurrency());
  CostWeights weights = objective->weights();
  weights.use_layer2 = settings_.features.layer2;
  board_ = std::make_shared<SolutionBoard>(n, weights, settings_);
  instances_.clear();
  instances_.resize(n);

  // Instance 0 runs in this thread, the others in threads of their own (each builds its own
  // workspaces). This thread also watches the termination condition (OMPL's condition
  // objects are not meant to be polled from several threads) and samples the timeline:
  // between instance 0's iterations, then, once instance 0 is done, until the others are.
  // (Running instance 0 here also spares a single-threaded run a thread and its fresh
  // allocator arena, which cost about a millisecond before the first solution.)
  std::atomic<unsigned int> running{n - 1};
  std::vector<std::exception_ptr> errors(n);
  std::vector<std::thread> threads;
  for (unsigned int i = 1; i < n; ++i) {
    threads.emplace_back([this, i, objective, &starts, &goals, &running, &errors] {
      try {
        instances_[i] = std::make_unique<Instance>(si_, *objective, settings_, i, *board_, starts, goals);
        instances_[i]->run();
      } catch (...) {
        errors[i] = std::current_exception();
        board_->requestStop();
      }
      running.fetch_sub(1, std::memory_order_acq_rel);
    });
  }
  double next_sample = 0.0;
  const std::function<void()> watch = [&] {
    if (ptc()) board_->requestStop();
    const double now = board_->elapsed();
    if (now >= next_sample) {
      board_->sample();
      next_sample = now + settings_.timeline_period;
    }
  };
  try {
    instances_[0] = std::make_unique<Instance>(si_, *objective, settings_, 0, *board_, starts, goals);
    instances_[0]->run(&watch);
  } catch (...) {
    errors[0] = std::current_exception();
    board_->requestStop();
  }
  while (running.load(std::memory_order_acquire) > 0) {
    watch();
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  for (std::thread& t : threads) t.join();
  board_->sample();
  for (ompl::base::State* s : goal_storage) si_->freeState(s);
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  // An instance whose roots are invalid returns at once (the same for every instance).
  if (instances_.front()->startTree().roots.empty()) return ompl::base::PlannerStatus::INVALID_START;
  if (instances_.front()->goalTree().roots.empty()) return ompl::base::PlannerStatus::INVALID_GOAL;

  const auto best = board_->best();
  if (!best) return ompl::base::PlannerStatus::TIMEOUT;
  auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
  ompl::base::State* s = si_->allocState();
  for (const Eigen::VectorXd& q : best->path) {
    copyToState(q, s);
    path->append(s);
  }
  si_->freeState(s);
  ompl::base::PlannerSolution solution(path);
  solution.setPlannerName(getName());
  solution.setOptimized(pdef_->getOptimizationObjective(), ompl::base::Cost(-best->cost.clearance.layer1), false);
  pdef_->addSolutionPath(solution);
  return ompl::base::PlannerStatus::EXACT_SOLUTION;
}

std::optional<BiRRTStarSolution> BiRRTStar::bestSolution() const {
  const auto board = board_;
  return board ? board->best() : std::nullopt;
}

std::vector<ProgressSample> BiRRTStar::timeline() const { return board_ ? board_->timeline() : std::vector<ProgressSample>{}; }

BiRRTStarCounters BiRRTStar::counters() const { return board_ ? board_->totals() : BiRRTStarCounters{}; }

double BiRRTStar::firstSolutionTime() const { return board_ ? board_->firstSolutionTime() : -1.0; }

void BiRRTStar::getPlannerData(ompl::base::PlannerData& data) const {
  ompl::base::Planner::getPlannerData(data);
  if (instances_.empty()) return;
  const Instance& inst = *instances_.front();
  for (const auto* tree : {&inst.startTree(), &inst.goalTree()}) {
    std::vector<Instance::Motion*> motions;
    tree->nn->list(motions);
    for (const Instance::Motion* m : motions) {
      if (m->parent == nullptr) {
        if (tree->start) data.addStartVertex(ompl::base::PlannerDataVertex(m->state, 1));
        else data.addGoalVertex(ompl::base::PlannerDataVertex(m->state, 2));
      } else {
        data.addEdge(ompl::base::PlannerDataVertex(m->parent->state, tree->start ? 1 : 2),
                     ompl::base::PlannerDataVertex(m->state, tree->start ? 1 : 2));
      }
    }
  }
}

}  // namespace safeplan::omplx
