#include "birrt_instance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>

#include "safeplan/ompl/joint_space.hpp"

namespace safeplan::omplx {

using Motion = BiRRTStar::Instance::Motion;

BiRRTStar::Instance::Instance(const ompl::base::SpaceInformationPtr& si, const SafetyObjective& objective,
                              const BiRRTStarSettings& settings, std::size_t index, SolutionBoard& board,
                              const std::vector<const ompl::base::State*>& starts,
                              const std::vector<const ompl::base::State*>& goals)
    : si_(si), objective_(objective), settings_(settings), weights_(objective.weights()), index_(index), board_(board),
      counters_(board.counters(index)), ws_(objective.makeWorkspace()), dof_(si->getStateDimension()) {
  weights_.use_layer2 = settings.features.layer2;
  // Each instance has its own stream, a function of (seed, index) only.
  std::seed_seq seq{static_cast<std::uint32_t>(settings.seed), static_cast<std::uint32_t>(settings.seed >> 32),
                    static_cast<std::uint32_t>(index)};
  rng_.seed(seq);
  for (Tree* t : {&start_tree_, &goal_tree_}) {
    t->start = t == &start_tree_;
    t->nn = std::make_shared<ompl::NearestNeighborsGNATNoThreadSafety<Motion*>>();
    t->nn->setDistanceFunction([this](const Motion* a, const Motion* b) { return si_->distance(a->state, b->state); });
  }
  // Roots: only valid states (an invalid start or goal cannot be left or reached).
  for (const ompl::base::State* s : starts) addRoot(start_tree_, s);
  for (const ompl::base::State* s : goals) addRoot(goal_tree_, s);
  if (!start_tree_.roots.empty()) start_state_cost_ = start_tree_.roots.front()->state_cost;
  // Eq. 8 with several goals: the paper takes the goal nearest to the sample, which is not
  // optimistic for paths ending at another goal. The componentwise best over all goal
  // roots is a bound for every one of them.
  if (!goal_tree_.roots.empty()) {
    double clearance = -std::numeric_limits<double>::infinity(), awareness = std::numeric_limits<double>::infinity();
    for (const Motion* r : goal_tree_.roots) {
      clearance = std::max(clearance, r->state_cost.clearance.layer1);
      awareness = std::min(awareness, r->state_cost.awareness.layer1);
    }
    goal_state_cost_best_ = Cost::of(clearance, awareness);
  }
}

BiRRTStar::Instance::~Instance() {
  for (auto& m : motions_) si_->freeState(m->state);
}

Motion* BiRRTStar::Instance::newMotion(const ompl::base::State* state, const Cost& state_cost, bool start_tree) {
  auto m = std::make_unique<Motion>();
  m->state = si_->cloneState(state);
  m->state_cost = state_cost;
  m->start_tree = start_tree;
  motions_.push_back(std::move(m));
  return motions_.back().get();
}

Motion* BiRRTStar::Instance::addRoot(Tree& tree, const ompl::base::State* state) {
  if (!si_->satisfiesBounds(state) || !objective_.model().stateValid(values(state), *ws_)) return nullptr;
  Motion* m = newMotion(state, objective_.stateCostOf(values(state), *ws_), tree.start);
  tree.roots.push_back(m);
  tree.nn->add(m);
  counters_.add(counters_.states);
  return m;
}

void BiRRTStar::Instance::sample(ompl::base::State* out, bool& forced) {
  forced = false;
  if (!forced_.empty()) {  // C-Forest: the shared solution's states first
    std::copy(forced_.front().begin(), forced_.front().end(), values(out));
    forced_.pop_front();
    forced = true;
    return;
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (settings_.features.local_biasing && bias_solution_ && unit(rng_) < settings_.local_bias_probability) {
    sampleBall(*bias_solution_, out);
    return;
  }
  const auto& bounds = si_->getStateSpace()->as<ompl::base::RealVectorStateSpace>()->getBounds();
  double* v = values(out);
  for (std::size_t j = 0; j < dof_; ++j) v[j] = bounds.low[j] + unit(rng_) * (bounds.high[j] - bounds.low[j]);
}

// §5.1.3: a uniform sample in the ball that passes through the two ends of the segment that
// weighs most on the solution's cost (Fig. 6): centred on the segment's midpoint, with half
// its length as radius. With two objectives, "worst" is the smallest scalarKey (Eq. 2
// against the path's cost), a strict weak order unlike >_g.
void BiRRTStar::Instance::sampleBall(const BiRRTStarSolution& solution, ompl::base::State* out) {
  std::size_t worst = 0;
  double worst_key = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < solution.segments.size(); ++i) {
    const double key = scalarKey(solution.segments[i], solution.cost, weights_);
    if (key < worst_key) {
      worst_key = key;
      worst = i;
    }
  }
  const Eigen::VectorXd& a = solution.path[worst];
  const Eigen::VectorXd& b = solution.path[worst + 1];
  const Eigen::VectorXd centre = 0.5 * (a + b);
  const double radius = 0.5 * (b - a).norm();
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd direction(static_cast<Eigen::Index>(dof_));
  for (Eigen::Index j = 0; j < direction.size(); ++j) direction[j] = gauss(rng_);
  const double norm = direction.norm();
  if (norm > 0) direction /= norm;
  // Radius distributed as u^(1/d): uniform in the d-dimensional ball.
  const double r = radius * std::pow(unit(rng_), 1.0 / static_cast<double>(dof_));
  copyToState(centre + r * direction, out);
  si_->enforceBounds(out);
}

// Eq. 8 on state costs: every path through a state also passes through the start and one of
// the goal roots, and a path's cost is never better than the cost of any of its states
// (the segments include their ends), so the worst of the three state costs is an
// optimistic (admissible) bound for every path through the state. (A segment's cost would
// not be: the best path through the state need not use that segment.)
Cost BiRRTStar::Instance::optimisticCost(const Cost& state_cost) const {
  return worstOf(worstOf(state_cost, start_state_cost_), goal_state_cost_best_);
}

// The pruning tests compare layer 1 only: the bounds are optimistic for the worst values,
// and Eq. 2 is monotone in each component, so "the best is preferred over the bound" implies
// "the best is preferred over every cost the bound dominates".
bool BiRRTStar::Instance::cannotImprove(const Cost& optimistic) const {
  return bound_ && preferredOnLayer1(*bound_, optimistic, weights_);
}

SegmentCost BiRRTStar::Instance::segmentCost(const Motion* a, const ompl::base::State* b) {
  counters_.add(counters_.segment_evaluations);
  return objective_.segmentCostOf(values(a->state), values(b), *ws_);
}

std::size_t BiRRTStar::Instance::neighbourCount(const Tree& tree) const {
  // k-nearest RRT*: k = k_RRT* log(n) with k_RRT* = e (1 + 1/d) (Karaman & Frazzoli), the
  // k-nearest form of Condition 3.
  const double n = static_cast<double>(tree.nn->size());
  const double k_rrt = std::numbers::e * (1.0 + 1.0 / static_cast<double>(dof_));
  return static_cast<std::size_t>(std::ceil(k_rrt * std::log(n + 1.0)));
}

BiRRTStar::Instance::StepResult BiRRTStar::Instance::steer(Tree& tree, const ompl::base::State* target,
                                                            bool may_reject) {
  Motion probe;
  probe.state = const_cast<ompl::base::State*>(target);  // only read by the distance function
  Motion* nearest = tree.nn->nearest(&probe);
  const double d = si_->distance(nearest->state, target);
  if (d <= 1e-12) return {Step::Reached, nearest};  // already in the tree
  ompl::base::State* q = si_->allocState();
  counters_.add(counters_.states_generated);
  const bool reached = d <= settings_.range;
  if (reached) {
    si_->copyState(q, target);
  } else {
    si_->getStateSpace()->interpolate(nearest->state, target, settings_.range / d, q);
  }
  // Until a first solution the tree's costs decide nothing (§5.1.4: RRT-Connect), so the
  // state cost waits, like the segments' awareness (completeCosts()).
  const bool defer = !optimizing();
  const Cost state_cost = defer ? Cost::identity() : objective_.stateCostOf(values(q), *ws_);
  StepResult result;
  if (!defer && !(state_cost.clearance.layer1 > 0.0)) {
    // In contact with an obstacle: no segment to it can be free.
  } else if (may_reject && settings_.features.rejection && cannotImprove(optimisticCost(state_cost))) {
    counters_.add(counters_.rejected);  // §5.1.1
  } else if (Motion* m = insert(tree, q, state_cost, nearest)) {
    result = {reached ? Step::Reached : Step::Advanced, m};
  }
  si_->freeState(q);
  return result;
}

Motion* BiRRTStar::Instance::insert(Tree& tree, ompl::base::State* q, const Cost& state_cost, Motion* nearest) {
  Motion* parent = nullptr;
  SegmentCost parent_segment;
  Cost parent_cost;
  std::vector<Motion*> neighbours;
  std::vector<SegmentCost> known;
  std::vector<bool> have;
  const bool defer = !optimizing();
  if (defer) {
    // §5.1.4 anytime: until a first solution, RRT-Connect: the nearest state is the parent,
    // and only the segment's validity is needed now (issue 15: the validity-only check, no
    // clearance value); its cost is made when a solution needs it (completeChain()).
    counters_.add(counters_.segment_evaluations);
    if (!objective_.segmentFreeOf(values(nearest->state), values(q), *ws_)) return nullptr;
    parent_segment.valid = true;
    parent = nearest;
  } else {
    Motion probe;
    probe.state = q;
    tree.nn->nearestK(&probe, neighbourCount(tree), neighbours);
    if (std::find(neighbours.begin(), neighbours.end(), nearest) == neighbours.end()) neighbours.insert(neighbours.begin(), nearest);
    known.resize(neighbours.size());
    have.assign(neighbours.size(), false);
    auto evaluate = [&](std::size_t i) {
      known[i] = segmentCost(neighbours[i], q);
      have[i] = true;
      counters_.add(counters_.rewire_tests);
      if (!known[i].valid) return;
      const Cost c = extend(neighbours[i]->cost, known[i].cost);
      if (parent == nullptr || preferred(c, parent_cost, weights_)) {
        parent = neighbours[i];
        parent_cost = c;
        parent_segment = known[i];
      }
    };
    if (settings_.features.fast_estimation) {
      // §5.1.2, Algorithm 3. Eq. 9 estimates each candidate's segment by the worst of its end
      // states' costs, an optimistic bound; Sort() orders the candidates by scalarKey() of the
      // estimated path cost (descending; >_g is not a strict weak order). A candidate is
      // evaluated exactly only while its estimate could still beat the best found so far;
      // this generalises Algorithm 3's early break (it skips every candidate whose optimistic
      // cost the best already beats, not only when the next one is beaten).
      std::vector<Cost> estimate(neighbours.size());
      std::vector<double> key(neighbours.size());
      for (std::size_t i = 0; i < neighbours.size(); ++i) {
        estimate[i] = extend(neighbours[i]->cost, worstOf(neighbours[i]->state_cost, state_cost));
        key[i] = scalarKey(estimate[i], state_cost, weights_);
      }
      std::vector<std::size_t> order(neighbours.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return key[a] != key[b] ? key[a] > key[b] : a < b;
      });
      for (const std::size_t i : order) {
        if (parent != nullptr && preferredOnLayer1(parent_cost, estimate[i], weights_)) {
          counters_.add(counters_.rewire_skipped);
          continue;
        }
        evaluate(i);
      }
    } else {
      // Algorithm 2: the segment from the nearest state must be free, then every neighbour
      // is tried.
      const std::size_t i0 = static_cast<std::size_t>(std::find(neighbours.begin(), neighbours.end(), nearest) - neighbours.begin());
      evaluate(i0);
      if (parent == nullptr) return nullptr;
      for (std::size_t i = 0; i < neighbours.size(); ++i) {
        if (i != i0) evaluate(i);
      }
    }
    if (parent == nullptr) return nullptr;
  }
  Motion* m = newMotion(q, state_cost, tree.start);
  m->parent = parent;
  parent->children.push_back(m);
  m->segment = parent_segment.cost;
  m->cost = parent_cost;
  if (defer) {
    m->pending = true;
    pending_costs_ = true;
  }
  tree.nn->add(m);
  counters_.add(counters_.states);
  if (optimizing()) rewire(m, neighbours, known, have);
  return m;
}

// Algorithm 2's second loop: a neighbour whose path through the new state is preferred is
// re-parented to it, and the costs below it follow (Eq. 7).
void BiRRTStar::Instance::rewire(Motion* m, const std::vector<Motion*>& neighbours,
                                 const std::vector<SegmentCost>& known, const std::vector<bool>& have) {
  for (std::size_t i = 0; i < neighbours.size(); ++i) {
    Motion* n = neighbours[i];
    if (n == m->parent || n->parent == nullptr || n->removed) continue;  // roots keep their cost
    if (settings_.features.fast_estimation) {
      // Eq. 9 again: if even the optimistic estimate cannot beat n's cost, skip the exact one.
      const Cost estimate = extend(m->cost, worstOf(m->state_cost, n->state_cost));
      if (preferredOnLayer1(n->cost, estimate, weights_)) {
        if (!have[i]) {  // an exact cost spared (a known one would have cost nothing)
          counters_.add(counters_.rewire_skipped);
        }
        continue;
      }
    }
    SegmentCost segment;
    if (have[i]) {
      segment = known[i];  // the segment n -> m was evaluated for the choice of parent
    } else {
      segment = segmentCost(m, n->state);
      counters_.add(counters_.rewire_tests);
    }
    if (!segment.valid) continue;
    const Cost c = extend(m->cost, segment.cost);
    if (!preferred(c, n->cost, weights_) || isAncestor(n, m)) continue;
    auto& siblings = n->parent->children;
    siblings.erase(std::find(siblings.begin(), siblings.end(), n));
    n->parent = m;
    m->children.push_back(n);
    n->segment = segment.cost;
    n->cost = c;
    propagate(n);
    rewired_since_reevaluation_ = true;
  }
}

bool BiRRTStar::Instance::isAncestor(const Motion* candidate, const Motion* of) {
  for (const Motion* p = of; p != nullptr; p = p->parent) {
    if (p == candidate) return true;
  }
  return false;
}

void BiRRTStar::Instance::propagate(Motion* m) {
  std::vector<Motion*> stack{m};
  while (!stack.empty()) {
    Motion* p = stack.back();
    stack.pop_back();
    for (Motion* c : p->children) {
      c->cost = extend(p->cost, c->segment);
      stack.push_back(c);
    }
  }
}

void BiRRTStar::Instance::connect(Tree& tree, Motion* target) {
  // RRT-Connect's greedy connect (Fig. 5b): step from the other side toward the new state
  // until it is reached or the way is blocked.
  for (;;) {
    const StepResult r = steer(tree, target->state, false);
    if (r.step == Step::Trapped) return;
    if (r.step == Step::Reached) {
      recordConnection(target, r.motion);
      return;
    }
  }
}

void BiRRTStar::Instance::recordConnection(Motion* a, Motion* b) {
  Motion* s = a->start_tree ? a : b;
  Motion* g = a->start_tree ? b : a;
  connections_.emplace_back(s, g);
  counters_.add(counters_.connections);
  // The solution's own motions first: its cost is known, and offered, before the rest of the
  // trees' deferred costs are made (improve() makes them once it has set the bound).
  completeChain(s);
  completeChain(g);
  auto solution = solutionThrough(s, g);
  if (solution && (!own_best_ || preferred(solution->cost, own_best_->cost, weights_))) improve(std::move(*solution));
}

std::optional<BiRRTStarSolution> BiRRTStar::Instance::solutionThrough(Motion* start_side, Motion* goal_side) const {
  if (start_side->removed || goal_side->removed) return std::nullopt;
  std::vector<const Motion*> chain;
  for (const Motion* p = start_side; p != nullptr; p = p->parent) chain.push_back(p);
  std::reverse(chain.begin(), chain.end());
  BiRRTStarSolution s;
  for (const Motion* m : chain) {
    s.path.push_back(toVector(m->state, dof_));
    if (m->parent != nullptr) s.segments.push_back(m->segment);
  }
  // The goal side, from the meeting state to its root; the meeting state is already there.
  for (const Motion* p = goal_side; p->parent != nullptr; p = p->parent) {
    s.path.push_back(toVector(p->parent->state, dof_));
    s.segments.push_back(p->segment);  // the same segment walked the other way
  }
  s.cost = Cost::identity();
  for (const Cost& c : s.segments) s.cost = extend(s.cost, c);  // Eq. 7 from the start
  if (s.segments.empty()) return std::nullopt;  // start = goal: nothing to plan
  return s;
}

void BiRRTStar::Instance::reevaluateConnections() {
  // Rewiring changes the costs of the trees' paths, hence of the paths through earlier
  // connections. Costs can change either way by >_g, so every connection is looked at.
  std::erase_if(connections_, [](const auto& c) { return c.first->removed || c.second->removed; });
  for (const auto& [s, g] : connections_) {
    auto solution = solutionThrough(s, g);
    if (solution && (!own_best_ || preferred(solution->cost, own_best_->cost, weights_))) improve(std::move(*solution));
  }
}

void BiRRTStar::Instance::improve(BiRRTStarSolution solution) {
  solution.time = board_.elapsed();
  solution.instance = static_cast<int>(index_);
  own_best_ = solution;
  if (!bound_ || preferred(solution.cost, *bound_, weights_)) {
    setBound(solution.cost);
    bias_solution_ = solution;
  }
  board_.offer(std::move(solution));
  if (settings_.features.pruning) prune();
}

void BiRRTStar::Instance::setBound(const Cost& bound) {
  bound_ = bound;
  completeCosts();  // from now on the search optimises: every cost must be known
}

// The deferred part of the anytime phase for one motion: its state cost and its segment's
// cost (Algorithm 4's clearance and the awareness), which the validity-only check left out.
void BiRRTStar::Instance::completeMotion(Motion* m) {
  m->pending = false;
  m->state_cost = objective_.stateCostOf(values(m->state), *ws_);
  if (m->parent != nullptr) {
    const double* a = values(m->parent->state);
    const double* b = values(m->state);
    m->segment = Cost::of(objective_.segmentClearanceOf(a, b, *ws_), objective_.segmentAwarenessOf(a, b, *ws_));
  }
}

// The motions from m up to its root, their costs made and their path costs followed down the
// chain (Eq. 7), so that a solution through m has its cost; the rest of the tree waits.
void BiRRTStar::Instance::completeChain(Motion* m) {
  std::vector<Motion*> chain;
  for (Motion* p = m; p != nullptr; p = p->parent) chain.push_back(p);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    Motion* p = *it;
    if (p->pending) completeMotion(p);
    if (p->parent != nullptr) p->cost = extend(p->parent->cost, p->segment);
  }
}

// The deferred part of the anytime phase: the state costs, the segments' costs and the path
// costs of the motions added before a first solution (parents before children).
void BiRRTStar::Instance::completeCosts() {
  if (!pending_costs_) return;
  pending_costs_ = false;
  for (const auto& owned : motions_) {
    Motion* m = owned.get();
    if (m->pending) completeMotion(m);
  }
  for (Tree* t : {&start_tree_, &goal_tree_}) {
    for (Motion* root : t->roots) propagate(root);
  }
}

void BiRRTStar::Instance::pullShared() {
  if (!settings_.features.cforest) return;
  const std::uint64_t version = board_.version();
  if (version == seen_version_) return;
  seen_version_ = version;
  auto shared = board_.best();
  if (!shared || shared->instance == static_cast<int>(index_)) return;
  if (bound_ && !preferred(shared->cost, *bound_, weights_)) return;
  // §5.1.6: the shared solution's cost bounds this instance's search, and its states are
  // inserted into this instance's trees (the ends are the roots already).
  counters_.add(counters_.shared_received);
  setBound(shared->cost);
  for (std::size_t i = 1; i + 1 < shared->path.size(); ++i) {
    forced_.emplace_back(shared->path[i].data(), shared->path[i].data() + dof_);
  }
  bias_solution_ = std::move(shared);
  if (settings_.features.pruning) prune();
}

// §5.1.7: the rejection test of §5.1.1 applied to the states already in the trees. A state
// on the best path is never removed (its optimistic cost is no worse than the path's).
void BiRRTStar::Instance::prune() {
  if (!bound_) return;
  for (const auto& owned : motions_) {
    Motion* m = owned.get();
    if (m->removed || m->parent == nullptr) continue;
    if (cannotImprove(optimisticCost(m->state_cost))) removeSubtree(m->start_tree ? start_tree_ : goal_tree_, m);
  }
}

void BiRRTStar::Instance::removeSubtree(Tree& tree, Motion* m) {
  // As in the paper, the branches below a removed state go with it.
  auto& siblings = m->parent->children;
  siblings.erase(std::find(siblings.begin(), siblings.end(), m));
  m->parent = nullptr;
  std::vector<Motion*> stack{m};
  while (!stack.empty()) {
    Motion* p = stack.back();
    stack.pop_back();
    p->removed = true;
    tree.nn->remove(p);
    counters_.add(counters_.states, -1);
    counters_.add(counters_.pruned);
    for (Motion* c : p->children) stack.push_back(c);
    p->children.clear();
  }
}

void BiRRTStar::Instance::run(const std::function<void()>* watch) {
  if (!hasRoots()) return;
  Tree* a = &start_tree_;
  Tree* b = &goal_tree_;
  ompl::base::State* target = si_->allocState();
  for (;;) {
    if (watch != nullptr) (*watch)();
    if (board_.stopRequested() || !board_.takeIteration()) break;
    ++iteration_;
    counters_.add(counters_.iterations);
    pullShared();
    bool forced = false;
    sample(target, forced);
    StepResult r;
    if (forced) {
      // A shared state is reached step by step (it lies on a valid path), never rejected.
      do {
        r = steer(*a, target, false);
      } while (r.step == Step::Advanced);
    } else {
      r = steer(*a, target, true);
    }
    if (r.motion != nullptr) connect(*b, r.motion);
    if (iteration_ % 32 == 0 && rewired_since_reevaluation_) {
      reevaluateConnections();
      rewired_since_reevaluation_ = false;
    }
    std::swap(a, b);
  }
  si_->freeState(target);
}

}  // namespace safeplan::omplx
