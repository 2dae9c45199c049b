#include "safeplan/safety/path_shortening.hpp"

#include <chrono>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

namespace safeplan {
namespace {

// A move: waypoints[first] and waypoints[last] stay, those between them are replaced by
// `inner` (none for a shortcut between two vertices, two points for one between two points
// inside segments first and last - 1).
struct Move {
  std::size_t first = 0, last = 0;
  std::vector<Eigen::VectorXd> inner;
  std::vector<SegmentCost> segments;  ///< the new segments, waypoints[first] -> inner... -> waypoints[last]
  Cost total;                         ///< the path's cost with the move applied
  double gain = 0.0;                  ///< [rad] length removed
  bool improving = false;             ///< layer 1 better in at least one objective
};

// The path under shortening, each segment's verdict kept: a move checks only its new segments.
class WorkingPath {
 public:
  WorkingPath(const std::vector<Eigen::VectorXd>& path, const PathCost& cost)
      : waypoints_(path), segments_(cost.segments), total_(cost.total) {}

  std::size_t size() const { return waypoints_.size(); }
  const Eigen::VectorXd& waypoint(std::size_t i) const { return waypoints_[i]; }
  const std::vector<Eigen::VectorXd>& waypoints() const { return waypoints_; }
  double segmentLength(std::size_t k) const { return (waypoints_[k + 1] - waypoints_[k]).norm(); }

  // Checks `move`'s new segments against the path's layer-1 cost; true when it shortens the
  // path by at least `min_gain` (looked at first: it costs no segment check) and each new
  // segment is valid and no worse in either objective, with move.segments, total, gain and
  // improving set.
  bool check(Move& move, double min_gain, const CostEvaluator& evaluator, CostWorkspace& ws) const {
    std::vector<const Eigen::VectorXd*> chain{&waypoints_[move.first]};
    for (const Eigen::VectorXd& q : move.inner) chain.push_back(&q);
    chain.push_back(&waypoints_[move.last]);
    double old_length = 0.0, new_length = 0.0;
    for (std::size_t k = move.first; k < move.last; ++k) old_length += segmentLength(k);
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) new_length += (*chain[k + 1] - *chain[k]).norm();
    move.gain = old_length - new_length;
    if (move.gain < min_gain) return false;
    move.segments.clear();
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
      // Validity and clearance first: the awareness is computed only for a segment whose
      // clearance passes.
      SegmentCost s = evaluator.segmentValidity(chain[k]->data(), chain[k + 1]->data(), ws);
      if (!s.valid || s.cost.clearance.layer1 < total_.clearance.layer1) return false;
      const double deviation = evaluator.segmentAwareness(chain[k]->data(), chain[k + 1]->data(), ws);
      if (deviation > total_.awareness.layer1) return false;
      s.cost = Cost::of(s.cost.clearance.layer1, deviation);  // as segmentCost() makes it
      move.segments.push_back(s);
    }
    move.total = Cost::identity();
    for (std::size_t k = 0; k < move.first; ++k) move.total = extend(move.total, segments_[k].cost);  // Eq. 7
    for (const SegmentCost& s : move.segments) move.total = extend(move.total, s.cost);
    for (std::size_t k = move.last; k < segments_.size(); ++k) move.total = extend(move.total, segments_[k].cost);
    move.improving = move.total.clearance.layer1 > total_.clearance.layer1 ||
                     move.total.awareness.layer1 < total_.awareness.layer1;
    return true;
  }

  void apply(Move&& move) {
    const auto first = static_cast<std::ptrdiff_t>(move.first), last = static_cast<std::ptrdiff_t>(move.last);
    waypoints_.erase(waypoints_.begin() + first + 1, waypoints_.begin() + last);
    waypoints_.insert(waypoints_.begin() + first + 1, move.inner.begin(), move.inner.end());
    segments_.erase(segments_.begin() + first, segments_.begin() + last);
    segments_.insert(segments_.begin() + first, move.segments.begin(), move.segments.end());
    total_ = move.total;
  }

 private:
  std::vector<Eigen::VectorXd> waypoints_;
  std::vector<SegmentCost> segments_;  ///< segments_[k]: waypoints_[k] -> waypoints_[k + 1]
  Cost total_;
};

// A shortcut between two vertices at least two apart (OMPL's reduceVertices and
// collapseCloseVertices draw such pairs); none when the path has fewer than 3 waypoints.
std::optional<Move> vertexShortcut(const WorkingPath& path, std::mt19937_64& rng) {
  if (path.size() < 3) return std::nullopt;
  std::uniform_int_distribution<std::size_t> pick(0, path.size() - 1);
  std::size_t a = pick(rng), b = pick(rng);
  if (a > b) std::swap(a, b);
  if (b < a + 2) return std::nullopt;
  Move m;
  m.first = a;
  m.last = b;
  return m;
}

// A shortcut between two points drawn uniformly along the path's length, inside two
// different segments (OMPL's shortcutPath); none when they fall in the same segment.
std::optional<Move> pointShortcut(const WorkingPath& path, std::mt19937_64& rng) {
  std::vector<double> cumulative{0.0};
  for (std::size_t k = 0; k + 1 < path.size(); ++k) cumulative.push_back(cumulative.back() + path.segmentLength(k));
  std::uniform_real_distribution<double> along(0.0, cumulative.back());
  double s1 = along(rng), s2 = along(rng);
  if (s1 > s2) std::swap(s1, s2);
  const auto segmentOf = [&](double s) {
    std::size_t k = 0;
    while (k + 2 < cumulative.size() && cumulative[k + 1] <= s) ++k;
    return k;
  };
  const std::size_t a = segmentOf(s1), b = segmentOf(s2);
  if (a == b) return std::nullopt;
  const auto point = [&](std::size_t k, double s) -> std::optional<Eigen::VectorXd> {
    const double length = cumulative[k + 1] - cumulative[k];
    const double t = (s - cumulative[k]) / length;
    // A point at a segment's end would make a segment of no length: the vertex move covers it.
    if (!(t > 1e-9 && t < 1.0 - 1e-9)) return std::nullopt;
    return Eigen::VectorXd(path.waypoint(k) + t * (path.waypoint(k + 1) - path.waypoint(k)));
  };
  auto p1 = point(a, s1), p2 = point(b, s2);
  if (!p1 || !p2) return std::nullopt;
  Move m;
  m.first = a;
  m.last = b + 1;
  m.inner = {std::move(*p1), std::move(*p2)};
  return m;
}

}  // namespace

double jointSpaceLength(const std::vector<Eigen::VectorXd>& path) {
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) length += (path[i + 1] - path[i]).norm();
  return length;
}

ShorteningResult shortenPath(const std::vector<Eigen::VectorXd>& path, const PathCost& cost,
                             const CostEvaluator& evaluator, CostWorkspace& ws, const ShorteningOptions& options) {
  if (path.size() < 2) throw std::invalid_argument("shortenPath: a path needs a start and a goal");
  if (!cost.valid || cost.segments.size() + 1 != path.size()) {
    throw std::invalid_argument("shortenPath: the cost given is not that of a valid path of " +
                                std::to_string(path.size()) + " waypoints");
  }
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto clockEnded = [&] {
    return options.time > 0.0 && std::chrono::duration<double>(Clock::now() - start).count() >= options.time;
  };

  WorkingPath working(path, cost);
  std::mt19937_64 rng(options.seed);
  ShorteningResult out;
  // A single straight segment is as short as it gets.
  while (working.size() > 2 && out.attempts < options.attempts) {
    if (clockEnded()) {
      out.clock_ended = true;
      break;
    }
    // Two candidates a round, drawn before either is checked so that the draws do not depend
    // on the checks' outcomes.
    std::optional<Move> candidates[2] = {vertexShortcut(working, rng), pointShortcut(working, rng)};
    std::optional<Move> chosen;
    for (std::optional<Move>& c : candidates) {
      if (out.attempts >= options.attempts) break;
      ++out.attempts;  // a draw that makes no move (two points in one segment) counts too
      if (!c || !working.check(*c, options.min_gain, evaluator, ws)) continue;
      // An improving move wins over one that is not; else the longer cut.
      if (!chosen || (c->improving && !chosen->improving) ||
          (c->improving == chosen->improving && c->gain > chosen->gain)) {
        chosen = std::move(c);
      }
    }
    if (!chosen) continue;
    ++out.accepted;
    if (chosen->improving) ++out.improving;
    working.apply(std::move(*chosen));
  }

  // Then each inner vertex once more, in order: dropped when the segment that replaces its
  // two passes the same test (a point shortcut leaves vertices that a later cut made nearly
  // collinear; fewer waypoints are fewer stops and blends for the time parameterisation). A
  // drop never lengthens the path, so any gain, even none, is enough.
  for (std::size_t i = 0; i + 2 < working.size();) {
    if (clockEnded()) {
      out.clock_ended = true;
      break;
    }
    Move drop;
    drop.first = i;
    drop.last = i + 2;
    ++out.drops_tried;
    if (working.check(drop, 0.0, evaluator, ws)) {
      ++out.accepted;
      if (drop.improving) ++out.improving;
      working.apply(std::move(drop));
    } else {
      ++i;
    }
  }

  out.path = working.waypoints();
  out.cost = evaluator.pathCost(out.path, ws);
  out.length = jointSpaceLength(out.path);
  // Each segment's cost is a function of its two ends, so this is the cost the moves were
  // judged by; a failure here is a bug in this file, not a property of the input.
  if (!out.cost.valid || out.cost.total.clearance.layer1 < cost.total.clearance.layer1 ||
      out.cost.total.awareness.layer1 > cost.total.awareness.layer1) {
    throw std::logic_error("shortenPath: the shortened path's cost is worse than the path's");
  }
  return out;
}

}  // namespace safeplan
