#include "safeplan/safety/blend_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "safeplan/model/blended_path.hpp"

namespace safeplan {
namespace {

constexpr double kSlack = 1e-4;          // [m] the chords' allowance, weighted
constexpr double kSmallestBlend = 1e-4;  // [rad] below this a blend is removed
constexpr int kHalvings = 10;

// How far [m] a point of any link moves, at most, per radian of joint motion in any
// direction: max over slots of sum_j R_j (Eq. 10 with |dq_j| <= |dq|), times the largest
// obstacle weight.
double weightedMotionPerRadian(const DistanceEngine& engine) {
  const std::size_t dof = engine.group().dof();
  const std::vector<double> zero(dof, 0.0), one(dof, 1.0);
  double per_radian = 0.0;
  for (std::size_t slot = 0; slot < engine.linkSlots().size(); ++slot) {
    per_radian = std::max(per_radian, engine.motionBound(slot, zero.data(), one.data()));
  }
  double weight = 0.0;
  for (const Obstacle& o : engine.obstacles()) weight = std::max(weight, o.weight);
  return per_radian * weight;
}

// A lower bound on the weighted clearance of an arc piece, -inf when a chord is invalid.
double arcClearance(const BlendedPath::Piece& arc, double motion, const CostEvaluator& evaluator, CostWorkspace& ws) {
  // Chords of angle theta have the sagitta r (1 - cos(theta / 2)) = 2 r sin^2(theta / 4); at
  // most kSlack / motion. (Through asin, not acos(1 - sagitta / r): a nearly straight
  // waypoint's huge radius would round that to acos(1) = 0 chords' angle.)
  const double sagitta = motion > 0.0 ? kSlack / motion : arc.radius;
  const double theta = sagitta >= arc.radius ? M_PI : 4.0 * std::asin(std::sqrt(0.5 * sagitta / arc.radius));
  const double angle = arc.length / arc.radius;
  const int chords = std::clamp(static_cast<int>(std::ceil(angle / theta)), 1, 100000);
  const auto point = [&](int k) { return arc.pointAt(arc.length * k / chords); };
  const double quarter = std::sin(0.25 * angle / chords);
  const double slack = motion * arc.radius * 2.0 * quarter * quarter;  // each chord's sagitta, moved
  double lowest = std::numeric_limits<double>::infinity();
  Eigen::VectorXd from = point(0);
  for (int k = 1; k <= chords; ++k) {
    const Eigen::VectorXd to = point(k);
    const SegmentCost s = evaluator.segmentValidity(from.data(), to.data(), ws);
    if (!s.valid) return -std::numeric_limits<double>::infinity();
    lowest = std::min(lowest, s.cost.clearance.layer1 - slack);
    from = to;
  }
  return lowest;
}

}  // namespace

BlendLimits limitBlends(const std::vector<Eigen::VectorXd>& path, const PathCost& cost, double max_deviation,
                        double margin, const CostEvaluator& evaluator, CostWorkspace& ws) {
  if (!cost.valid || cost.segments.size() + 1 != path.size()) {
    throw std::invalid_argument("limitBlends: the cost given is not that of a valid path of " +
                                std::to_string(path.size()) + " waypoints");
  }
  if (!(max_deviation >= 0.0) || !std::isfinite(max_deviation) || !(margin >= 0.0) || !std::isfinite(margin)) {
    throw std::invalid_argument("limitBlends: the deviation and the margin must be finite and >= 0");
  }
  const double floor = cost.total.clearance.layer1 - margin;
  const double motion = weightedMotionPerRadian(evaluator.clearance().engine());
  BlendLimits out;
  out.deviations.assign(path.size(), 0.0);
  out.curve_clearance = cost.total.clearance.layer1;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    // A waypoint's arc depends only on it and its two neighbours (it takes at most half of
    // each segment), so it is checked on a path of three.
    const std::vector<Eigen::VectorXd> corner{path[i - 1], path[i], path[i + 1]};
    double deviation = max_deviation;
    for (int h = 0; h <= kHalvings && deviation >= kSmallestBlend; ++h, deviation *= 0.5) {
      const BlendedPath curve(corner, std::vector<double>{0.0, deviation, 0.0});
      double lowest = std::numeric_limits<double>::infinity();
      for (const BlendedPath::Piece& p : curve.pieces()) {
        if (p.arc) lowest = std::min(lowest, arcClearance(p, motion, evaluator, ws));
      }
      if (lowest >= floor) {
        out.deviations[i] = deviation;
        if (std::isfinite(lowest)) out.curve_clearance = std::min(out.curve_clearance, lowest);
        break;
      }
    }
    if (out.deviations[i] < max_deviation) ++out.reduced;
    if (out.deviations[i] == 0.0 && max_deviation > 0.0) ++out.removed;
  }
  return out;
}

}  // namespace safeplan
