#include "safeplan/safety/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "safeplan/base/error.hpp"
#include "safeplan/model/configuration.hpp"

namespace safeplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSmallestMotion = 1e-6;  // [m] give up proving a segment free below this motion bound
// [m] How far a pair's bound is refined at most in the validity-only proofs (issue 15). Eq. 10
// may ask for a bound far above the pair's distance when the motion bound is large; refining
// the sphere trees that far costs more (every sphere within that distance of the torso's 167
// face planes) than the bisection that halves the motion bound. Soundness does not depend on it: a bound refined
// less is still a lower bound. 2 cm measured fastest on bench_planner's segment_self_collision
// (0.5, 1, 2, 5, 10 cm and none: 35, 35, 33, 35, 41 and 85 us).
constexpr double kRefineCap = 0.02;

// One element of Algorithm 4's queue: a (link, obstacle) pair on the sub-segment [ta, tb].
struct Entry {
  double ta, tb;
  double eta_a, eta_b;  // the pair's distances at the ends
  double lambda;        // the link's travel over [ta, tb] (SegmentTravel::over)
  double delta;         // Eq. 11
  double weight;
  int slot, obstacle;
  bool exact;  // eta_a, eta_b are real distances, not lower bounds
};

double estimate(double eta_a, double eta_b, double lambda) { return 0.5 * (eta_a + eta_b - lambda); }

// Algorithm 1's order as one number, smaller = more dangerous: the weighted estimate of a
// free entry (delta > 0), the raw one otherwise. Every non-positive estimate sorts before
// every positive one, as in Algorithm 1, because a free entry's key delta * wf is positive
// (wf is in (0, 1]; the floor keeps it positive for any weight).
double dangerKey(double delta, double weight) {
  return delta > 0.0 ? std::max(delta * weight, std::numeric_limits<double>::denorm_min()) : delta;
}

// The queue holds keys and indices into a pool of entries (16 bytes moved per heap step, not
// Entry's 72: the hottest instructions of bisect() under perf were the heap steps' moves).
// std heap functions keep the largest on top; "largest" here is the smallest key.
struct HeapItem {
  double key;
  std::uint32_t entry;
};
struct HeapLess {
  bool operator()(const HeapItem& a, const HeapItem& b) const { return a.key > b.key; }
};
constexpr HeapLess heapLess{};

// Replaces the top with `item` and restores the heap: std::pop_heap and std::push_heap in one
// sift-down. A bisected entry's halves are about as dangerous as it was, so the one put in its
// place usually stays near the top, where a pop would have sifted the heap's last item all the
// way down and the push sifted the half all the way up again.
void replaceTop(std::vector<HeapItem>& heap, HeapItem item) {
  const std::size_t n = heap.size();
  std::size_t i = 0;
  for (std::size_t child = 1; child < n; child = 2 * i + 1) {
    if (child + 1 < n && heapLess(heap[child], heap[child + 1])) ++child;  // the more dangerous child
    if (!heapLess(item, heap[child])) break;
    heap[i] = heap[child];
    i = child;
  }
  heap[i] = item;
}

}  // namespace

struct ClearanceWorkspace::Data {
  explicit Data(const DistanceEngine& engine) : distance(engine.makeWorkspace()) {}
  std::unique_ptr<DistanceWorkspace> distance;
  std::vector<double> bound_a, bound_b;
  DistanceReport ends_a, ends_b;  // without ranking: every pair at the two ends
  // Link-slot poses at the parameters t already visited: pairs bisected at the same t (and
  // the two ends) share one forward kinematics. Flat: entry i holds slots [i * n, (i+1) * n).
  std::vector<double> pose_t;
  std::vector<Eigen::Isometry3d> poses;
  std::vector<Entry> entries;  // Algorithm 4's queue: the entries, and the heap over them
  std::vector<HeapItem> heap;
  // The validity-only proofs (self pairs, or link-obstacle pairs): the pairs still unproven
  // on each interval (records in a flat pool, intervals as ranges of it), so that all pairs
  // share one forward kinematics per visited state; every pair's bounds at the ends; the
  // slots' motion bounds.
  struct ProofRecord {
    std::size_t pair;
    double eta_a, eta_b, lambda;
  };
  struct ProofInterval {
    double ta, tb;
    std::size_t begin, end;
  };
  std::vector<ProofRecord> proof_pool;
  std::vector<ProofInterval> proof_stack;
  std::vector<double> eta_m, eta_a, eta_b;
  std::vector<double> slot_lambda, pair_lambda;
  // Eq. 10 sharpened by the ends (SegmentTravel): the axis distances at both ends (slots x
  // dof), the travel of each pair that Eq. 10 as written leaves unproven, and the slots'
  // travels with a flag each (the obstacle pairs of a slot share one). Each end keeps the
  // configuration its table belongs to (empty: none yet) and which of its rows are made: a
  // planner segment asks for the same ends in Algorithm 4 and in the self proof, and a
  // validity-only motion check in the obstacle and the self proofs, so each end is framed
  // once (axisDistances() was 11 % of RRTConnect's first solution on balloons, measured by
  // perf, before); a proof needs only the rows of the slots its unproven pairs move (the
  // whole table had been 14 % of bench_planner's segment_self_collision under perf).
  struct AxisEnd {
    std::vector<double> key;
    std::vector<JointAxis> axes;
    std::vector<Eigen::Vector3d> centres;
    std::vector<double> table;
    std::vector<std::uint8_t> ready;
  };
  AxisEnd end_a, end_b;
  std::vector<SegmentTravel> travel, slot_travel;
  std::vector<std::uint8_t> slot_travel_ready;
  Eigen::VectorXd q;
};

ClearanceWorkspace::ClearanceWorkspace(const DistanceEngine& engine) : data_(std::make_unique<Data>(engine)) {
  data_->q.resize(static_cast<Eigen::Index>(engine.group().dof()));
  for (Data::AxisEnd* e : {&data_->end_a, &data_->end_b}) {
    e->axes.resize(engine.group().dof());
    e->centres.resize(engine.linkSlots().size());
    e->table.resize(engine.linkSlots().size() * engine.group().dof());
    e->ready.resize(engine.linkSlots().size());
  }
  data_->slot_travel.resize(engine.linkSlots().size());
  data_->slot_travel_ready.resize(engine.linkSlots().size());
}
ClearanceWorkspace::~ClearanceWorkspace() = default;

namespace {
using AxisEnd = ClearanceWorkspace::Data::AxisEnd;

// The ends' axis frames (axisFrame()) are taken right after the callers' first look at each
// end, where the engine's kinematics are at that end already: framing both once both ends had
// been looked at cost one more forward kinematics at qa per segment. Either end may hold its
// configuration already (a segment's qb is often the next one's qa): the two ends first trade
// places where that makes one of them hold it, with the rows it has made.
void matchEnds(const double* qa, const double* qb, std::size_t dof, ClearanceWorkspace::Data& d) {
  auto holds = [dof](const AxisEnd& e, const double* q) {
    return e.key.size() == dof && std::equal(e.key.begin(), e.key.end(), q);
  };
  if (!holds(d.end_a, qa) && (holds(d.end_b, qa) || holds(d.end_a, qb))) std::swap(d.end_a, d.end_b);
}

// Frames end `e` at q unless it holds q already.
void frameEnd(const DistanceEngine& engine, AxisEnd& e, const double* q, ClearanceWorkspace::Data& d) {
  const std::size_t dof = engine.group().dof();
  if (e.key.size() == dof && std::equal(e.key.begin(), e.key.end(), q)) return;
  engine.axisFrame(q, *d.distance, e.axes.data(), e.centres.data());
  std::fill(e.ready.begin(), e.ready.end(), 0);
  e.key.assign(q, q + dof);
}

// Slot `slot`'s row of axisDistances() at both framed ends, made once per end.
void rowsAtEnds(const DistanceEngine& engine, int slot, ClearanceWorkspace::Data& d) {
  if (slot < 0) return;
  const auto s = static_cast<std::size_t>(slot);
  for (AxisEnd* e : {&d.end_a, &d.end_b}) {
    if (e->ready[s]) continue;
    engine.axisRow(s, e->axes.data(), e->centres.data(), e->table.data() + s * engine.group().dof());
    e->ready[s] = 1;
  }
}
}  // namespace

SegmentClearance::SegmentClearance(const DistanceEngine& engine, ClearanceOptions options)
    : engine_(engine), options_(options) {
  // The floor bounds the work: near a contact, Algorithm 4 refines a pair down to sub-segments
  // whose motion bound is epsilon, so their count grows as 1 / epsilon (at 1e-9 m, cost ran
  // past 100 s and 600 MB; issue 13, item 11). A tenth of a millimetre is far below any
  // distance the models resolve (the sphere covers' tolerance is a centimetre).
  if (!(options_.epsilon >= kSmallestEpsilon) || !std::isfinite(options_.epsilon)) {
    throw SettingError("epsilon", "expected a clearance accuracy [m] of at least 0.0001");
  }
}

std::unique_ptr<ClearanceWorkspace> SegmentClearance::makeWorkspace() const {
  return std::make_unique<ClearanceWorkspace>(engine_);
}

ClearanceResult SegmentClearance::evaluate(const double* qa, const double* qb, ClearanceWorkspace& ws) const {
  return bisect(qa, qb, ws, Stop::AtEpsilon);
}

ClearanceResult SegmentClearance::bisect(const double* qa, const double* qb, ClearanceWorkspace& ws, Stop stop) const {
  ClearanceWorkspace::Data& d = ws.data();
  const std::size_t n_obs = engine_.obstacles().size();
  const std::size_t n_slots = engine_.linkSlots().size();
  const std::size_t dof = engine_.group().dof();
  ClearanceResult result;
  // Algorithm 4, first loop: every pair on the whole segment. The queue starts from cheap
  // lower bounds of the end distances (a sphere around each link); an entry gets its real
  // end distances only when it reaches the top. A lower bound only makes an entry look more
  // dangerous, so every entry that can decide the result is made exact first, and the
  // result is the one of Algorithm 4 run on real distances throughout.
  d.pose_t.clear();
  d.poses.clear();
  auto remember = [&](double t) {  // the workspace's kinematics are at q(t)
    d.pose_t.push_back(t);
    for (int li : engine_.linkSlots()) d.poses.push_back(d.distance->kinematics().rootTLink(li));
  };
  // Pose of a slot at q(t), from the cache or from one forward kinematics of q(t).
  auto slotPose = [&](double t, std::size_t slot) -> const Eigen::Isometry3d& {
    for (std::size_t i = 0; i < d.pose_t.size(); ++i) {
      if (d.pose_t[i] == t) return d.poses[i * n_slots + slot];
    }
    interpolate(qa, qb, t, dof, d.q.data());
    d.distance->kinematics().setConfiguration(d.q.data());
    remember(t);
    return d.poses[(d.pose_t.size() - 1) * n_slots + slot];
  };
  // With ranking, the end distances start as bounds; without, every pair is evaluated at
  // both ends first, as Algorithm 4 is written.
  const bool exact_ends = !options_.rank_pairs_by_bounds;
  // At both ends, the links' distances to the joints' axes too (each end framed once, at its
  // first look: frameEnd()): each slot's travel (SegmentTravel, Eq. 10 sharpened by the ends)
  // bounds Eq. 11's motion term on every sub-interval.
  matchEnds(qa, qb, dof, d);
  if (exact_ends) {
    engine_.obstacleDistances(qa, options_.model, *d.distance, d.ends_a);
    remember(0.0);
    frameEnd(engine_, d.end_a, qa, d);
    engine_.obstacleDistances(qb, options_.model, *d.distance, d.ends_b);
    remember(1.0);
    frameEnd(engine_, d.end_b, qb, d);
    d.bound_a = d.ends_a.pair_distance;
    d.bound_b = d.ends_b.pair_distance;
    result.evaluations = 2 * n_slots * n_obs;
  } else {
    engine_.obstacleDistanceBounds(qa, *d.distance, d.bound_a);
    remember(0.0);
    frameEnd(engine_, d.end_a, qa, d);
    engine_.obstacleDistanceBounds(qb, *d.distance, d.bound_b);
    remember(1.0);
    frameEnd(engine_, d.end_b, qb, d);
  }
  auto collide = [&](std::size_t slot, std::size_t obstacle) {
    result.collision = true;
    result.clearance = result.weighted_clearance = 0.0;
    result.link_slot = LinkSlot{static_cast<int>(slot)};
    result.obstacle = static_cast<int>(obstacle);
    result.weight = engine_.obstacles()[obstacle].weight;
    return result;
  };
  d.heap.clear();
  d.entries.clear();
  // Appends an entry to the pool and returns its heap item; push() also puts it on the heap
  // unordered (the first loop heaps all at once), queue() in order.
  auto pool = [&](const Entry& e) {
    d.entries.push_back(e);
    return HeapItem{dangerKey(e.delta, e.weight), static_cast<std::uint32_t>(d.entries.size() - 1)};
  };
  auto push = [&](const Entry& e) { d.heap.push_back(pool(e)); };
  auto queue = [&](const Entry& e) {
    push(e);
    std::push_heap(d.heap.begin(), d.heap.end(), heapLess);
  };
  auto replaceFront = [&](const Entry& e) { replaceTop(d.heap, pool(e)); };  // the top by e
  auto front = [&]() -> const Entry& { return d.entries[d.heap.front().entry]; };
  for (std::size_t s = 0; s < n_slots; ++s) {
    rowsAtEnds(engine_, static_cast<int>(s), d);
    d.slot_travel[s] = engine_.slotTravel(s, qa, qb, d.end_a.table.data(), d.end_b.table.data());
    const double lambda = d.slot_travel[s].over(0.0, 1.0);
    for (std::size_t o = 0; o < n_obs; ++o) {
      const double eta_a = d.bound_a[s * n_obs + o], eta_b = d.bound_b[s * n_obs + o];
      if (exact_ends && (eta_a <= 0.0 || eta_b <= 0.0)) return collide(s, o);
      push({0.0, 1.0, eta_a, eta_b, lambda, estimate(eta_a, eta_b, lambda), engine_.obstacles()[o].weight,
            static_cast<int>(s), static_cast<int>(o), exact_ends});
    }
  }
  if (d.heap.empty()) {
    result.clearance = result.weighted_clearance = kInf;
    return result;
  }
  std::make_heap(d.heap.begin(), d.heap.end(), heapLess);

  // Second loop: bisect the most dangerous entry until its bound is below epsilon (the
  // clearance, Eq. 12) or, for validity alone, until Eq. 10 proves every entry free: the top
  // is the most dangerous, so a positive estimate there is a positive one everywhere, bounds
  // included (they only under-estimate). A proof stops, conservatively, as a collision when
  // the top's motion bound falls below a micrometre, as the self-collision check does.
  auto refine = [&](const Entry& top) {
    if (stop == Stop::AtEpsilon) return !top.exact || top.lambda > options_.epsilon;
    return top.delta <= 0.0 && (!top.exact || top.lambda >= kSmallestMotion);
  };
  // At epsilon, an estimate <= 0 says only that the pair's clearance is at most epsilon / 2
  // (Eq. 12), not that it touches: the segment is refined on until it is proven free or a
  // contact is found, so that the clearance and the validity checks agree on every segment
  // (a baseline's path, proven free, is never scored as a collision). A segment proven free
  // that way gets clearance 0, the floor Eq. 12 allows.
  bool near_contact = false;
  Entry nearest{};
  auto more = [&] {
    if (refine(front())) return true;
    if (stop == Stop::AtProof || front().delta > 0.0) return false;
    near_contact = true;
    nearest = front();
    stop = Stop::AtProof;
    return refine(front());
  };
  while (more()) {
    const Entry e = front();  // replaced below by what refines it
    const auto slot = static_cast<std::size_t>(e.slot), obstacle = static_cast<std::size_t>(e.obstacle);
    if (!e.exact) {  // the whole segment of a pair not evaluated yet: its real end distances
      const double eta_a = engine_.pairDistanceAt(slotPose(0.0, slot), slot, obstacle, options_.model, *d.distance);
      const double eta_b = engine_.pairDistanceAt(slotPose(1.0, slot), slot, obstacle, options_.model, *d.distance);
      result.evaluations += 2;
      if (eta_a <= 0.0 || eta_b <= 0.0) return collide(slot, obstacle);
      replaceFront({e.ta, e.tb, eta_a, eta_b, e.lambda, estimate(eta_a, eta_b, e.lambda), e.weight, e.slot, e.obstacle, true});
      continue;
    }
    const double tm = 0.5 * (e.ta + e.tb);
    const double eta_m = engine_.pairDistanceAt(slotPose(tm, slot), slot, obstacle, options_.model, *d.distance);
    ++result.evaluations;
    if (eta_m <= 0.0) return collide(slot, obstacle);
    // Each half with its own travel (at most half the parent's where Eq. 10's lambda decides).
    const SegmentTravel& travel = d.slot_travel[slot];
    const double left = travel.over(e.ta, tm), right = travel.over(tm, e.tb);
    replaceFront({e.ta, tm, e.eta_a, eta_m, left, estimate(e.eta_a, eta_m, left), e.weight, e.slot, e.obstacle, true});
    queue({tm, e.tb, eta_m, e.eta_b, right, estimate(eta_m, e.eta_b, right), e.weight, e.slot, e.obstacle, true});
  }

  const Entry& top = front();
  if (top.delta <= 0.0) return collide(static_cast<std::size_t>(top.slot), static_cast<std::size_t>(top.obstacle));
  if (near_contact) {
    result.clearance = result.weighted_clearance = 0.0;
    result.weight = nearest.weight;
    result.link_slot = LinkSlot{nearest.slot};
    result.obstacle = nearest.obstacle;
    return result;
  }
  result.clearance = top.delta;
  result.weight = top.weight;
  result.weighted_clearance = top.delta * top.weight;
  result.link_slot = LinkSlot{top.slot};
  result.obstacle = top.obstacle;
  return result;
}

namespace {
// Appendix A's proof that a segment is free, for the validity-only checks: pairs (self pairs,
// or link-obstacle pairs) with lower bounds eta_a, eta_b on their distances at the ends and a
// bound on how far their points travel (Eq. 10: eta_a + eta_b > that travel proves a pair free
// on the segment). The ends are bounded first for every pair at once, by the cheapest bounds
// (`ends`), against Eq. 10's lambda; a pair that leaves unproven gets the travel sharpened by
// the ends (SegmentTravel, motion_bound.hpp), then is refined at both ends, each bound only as
// far as the proof needs it and at most kRefineCap, then bisected depth first: on each
// interval only the pairs still unproven, all at one midpoint (one forward kinematics), each
// sub-interval with its own travel. False at a contact (a bound <= 0, which the callee decides
// exactly) or when a travel falls below kSmallestMotion unproven.
//   ends(q, out):         a bound for every pair at q;
//   lambda(pair):         the pair's Eq. 10 bound over the whole segment;
//   travel(pair):         the pair's SegmentTravel, from the axis distances of the ends
//                         (each end framed at its first look, each row made by
//                         rowsAtEnds() as the pair's slots need it);
//   bound(q, pair, need): the pair's bound at q, refined as far as `need`;
//   apart(pair):          true when another proof holds the pair apart on the whole segment
//                         (a self pair's table), asked before its travel is made.
using ProofRecord = ClearanceWorkspace::Data::ProofRecord;

template <class Ends, class Lambda, class Travel, class Bound, class Apart>
bool proveFree(const DistanceEngine& engine, const double* qa, const double* qb, std::size_t pairs,
               ClearanceWorkspace::Data& d, Ends ends, Lambda lambda_of, Travel travel_of, Bound bound, Apart apart) {
  const std::size_t dof = engine.group().dof();
  auto& pool = d.proof_pool;
  pool.clear();
  d.proof_stack.clear();
  d.eta_a.resize(pairs);
  d.eta_b.resize(pairs);
  d.travel.resize(pairs);
  matchEnds(qa, qb, dof, d);
  ends(qa, d.eta_a.data());
  frameEnd(engine, d.end_a, qa, d);
  ends(qb, d.eta_b.data());
  frameEnd(engine, d.end_b, qb, d);
  // The pairs the cheap bounds leave unproven, refined at qa, then all of them at qb: one
  // forward kinematics per end, not one per pair and end.
  for (std::size_t pair = 0; pair < pairs; ++pair) {
    const double eta_a = d.eta_a[pair], eta_b = d.eta_b[pair];
    if (eta_a + eta_b > lambda_of(pair) && eta_a > 0.0 && eta_b > 0.0) continue;
    if (apart(pair)) continue;
    d.travel[pair] = travel_of(pair);
    const double lambda = d.travel[pair].over(0.0, 1.0);
    if (eta_a + eta_b > lambda && eta_a > 0.0 && eta_b > 0.0) continue;
    const double refined = bound(qa, pair, std::min(lambda - eta_b, kRefineCap));
    if (refined <= 0.0) return false;
    pool.push_back({pair, refined, eta_b, lambda});
  }
  std::size_t unproven = 0;
  for (ProofRecord r : pool) {
    r.eta_b = bound(qb, r.pair, std::min(r.lambda - r.eta_a, kRefineCap));
    if (r.eta_b <= 0.0) return false;
    if (r.eta_a + r.eta_b <= r.lambda) pool[unproven++] = r;  // Eq. 10 does not hold yet
  }
  pool.resize(unproven);
  if (!pool.empty()) d.proof_stack.push_back({0.0, 1.0, 0, pool.size()});
  while (!d.proof_stack.empty()) {
    const ClearanceWorkspace::Data::ProofInterval iv = d.proof_stack.back();
    d.proof_stack.pop_back();
    const double tm = 0.5 * (iv.ta + iv.tb);
    interpolate(qa, qb, tm, dof, d.q.data());
    d.eta_m.resize(iv.end - iv.begin);
    for (std::size_t i = iv.begin; i < iv.end; ++i) {
      const ProofRecord& r = pool[i];
      if (r.lambda < kSmallestMotion) return false;
      // Both halves are proven when eta_m exceeds each half's travel less its end's bound.
      const SegmentTravel& travel = d.travel[r.pair];
      const double need = std::min(
          std::max(travel.over(iv.ta, tm) - r.eta_a, travel.over(tm, iv.tb) - r.eta_b), kRefineCap);
      const double eta_m = bound(d.q.data(), r.pair, need);
      if (eta_m <= 0.0) return false;
      d.eta_m[i - iv.begin] = eta_m;
    }
    // Children: [ta, tm] then [tm, tb], each with the pairs still unproven there.
    for (int side = 0; side < 2; ++side) {
      const std::size_t begin = pool.size();
      const double ta = side == 0 ? iv.ta : tm, tb = side == 0 ? tm : iv.tb;
      for (std::size_t i = iv.begin; i < iv.end; ++i) {
        const ProofRecord r = pool[i];
        const double eta_m = d.eta_m[i - iv.begin];
        const double lambda = d.travel[r.pair].over(ta, tb);
        const double ea = side == 0 ? r.eta_a : eta_m, eb = side == 0 ? eta_m : r.eta_b;
        if (ea + eb <= lambda) pool.push_back({r.pair, ea, eb, lambda});
      }
      if (pool.size() > begin) d.proof_stack.push_back({ta, tb, begin, pool.size()});
    }
  }
  return true;
}
}  // namespace

bool SegmentClearance::selfCollisionFree(const double* qa, const double* qb, ClearanceWorkspace& ws) const {
  ClearanceWorkspace::Data& d = ws.data();
  DistanceWorkspace& dws = *d.distance;
  d.pair_lambda.resize(engine_.selfCollisionPairs().size());
  engine_.selfPairMotionBounds(qa, qb, d.pair_lambda.data());
  return proveFree(
      engine_, qa, qb, engine_.selfCollisionPairs().size(), d,
      [&](const double* q, double* out) { engine_.selfPairScreenBounds(q, dws, out); },
      [&](std::size_t pair) { return d.pair_lambda[pair]; },
      [&](std::size_t pair) {
        const auto [sa, sb] = engine_.selfPairSlots(pair);
        rowsAtEnds(engine_, sa, d);
        rowsAtEnds(engine_, sb, d);
        return engine_.selfPairTravel(pair, qa, qb, d.end_a.table.data(), d.end_b.table.data());
      },
      [&](const double* q, std::size_t pair, double need) { return engine_.selfPairDistanceBound(q, pair, dws, need); },
      [&](std::size_t pair) { return engine_.selfPairTableProvesApart(pair, qa, qb); });
}

bool SegmentClearance::obstacleFree(const double* qa, const double* qb, ClearanceWorkspace& ws) const {
  // The exact model has no sphere trees: Algorithm 4's bisection stopped at the proof.
  if (options_.model != DistanceModel::Spheres) return !bisect(qa, qb, ws, Stop::AtProof).collision;
  ClearanceWorkspace::Data& d = ws.data();
  DistanceWorkspace& dws = *d.distance;
  const std::size_t n_obs = engine_.obstacles().size();
  const std::size_t n_slots = engine_.linkSlots().size();
  d.slot_lambda.resize(n_slots);
  for (std::size_t s = 0; s < n_slots; ++s) d.slot_lambda[s] = engine_.motionBound(s, qa, qb);
  std::fill(d.slot_travel_ready.begin(), d.slot_travel_ready.end(), 0);
  return proveFree(
      engine_, qa, qb, n_slots * n_obs, d,
      [&](const double* q, double* out) { engine_.obstacleScreenBounds(q, dws, out); },
      [&](std::size_t pair) { return d.slot_lambda[pair / n_obs]; },
      [&](std::size_t pair) {
        const std::size_t s = pair / n_obs;
        if (!d.slot_travel_ready[s]) {
          rowsAtEnds(engine_, static_cast<int>(s), d);
          d.slot_travel[s] = engine_.slotTravel(s, qa, qb, d.end_a.table.data(), d.end_b.table.data());
          d.slot_travel_ready[s] = 1;
        }
        return d.slot_travel[s];
      },
      [&](const double* q, std::size_t pair, double need) {
        return engine_.obstaclePairBound(q, pair / n_obs, pair % n_obs, dws, need);
      },
      [](std::size_t) { return false; });
}

}  // namespace safeplan
