#include "safeplan/safety/cost.hpp"

#include <algorithm>
#include <cassert>
#include <numbers>

namespace safeplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double worse(Sense sense, double a, double b) { return sense == Sense::Maximize ? std::min(a, b) : std::max(a, b); }
double better(Sense sense, double a, double b) { return sense == Sense::Maximize ? std::max(a, b) : std::min(a, b); }
bool notWorse(Sense sense, double candidate, double reference) {
  return sense == Sense::Maximize ? candidate >= reference : candidate <= reference;
}

ObjectiveValue single(double value) { return {value, value, value, true}; }

ObjectiveValue neutral(Sense sense) {
  // layer1 starts at the best possible value (the worst of nothing); layer2 and last at
  // the worst, so that the first segment is an improvement and becomes both.
  const double best = sense == Sense::Maximize ? kInf : 0.0;
  const double worst = sense == Sense::Maximize ? -kInf : kInf;
  return {best, worst, worst, true};
}

ObjectiveValue worstValue(Sense sense, const ObjectiveValue& a, const ObjectiveValue& b) {
  return single(worse(sense, a.layer1, b.layer1));
}

// §5.1.5: while every segment keeps the objective at least as good as the one before,
// layer 2 stores the best value; from the first segment that makes it worse, the worst.
ObjectiveValue extendValue(Sense sense, const ObjectiveValue& path, const ObjectiveValue& next) {
  ObjectiveValue out;
  out.layer1 = worse(sense, path.layer1, next.layer1);
  out.last = next.layer1;
  out.escaping = path.escaping && notWorse(sense, next.layer1, path.last);
  out.layer2 = out.escaping ? better(sense, path.layer2, next.layer1) : worse(sense, path.layer2, next.layer1);
  return out;
}

// The value of one objective that Eq. 2 compares: layer 1, unless both costs share it.
std::pair<double, double> compared(const ObjectiveValue& a, const ObjectiveValue& b, bool use_layer2) {
  if (use_layer2 && a.layer1 == b.layer1) return {a.layer2, b.layer2};
  return {a.layer1, b.layer1};
}

double gOf(double c1, double a1, double c2, double a2, const CostWeights& w) {
  c1 = std::clamp(c1, w.clearance_floor, w.clearance_ceiling);
  c2 = std::clamp(c2, w.clearance_floor, w.clearance_ceiling);
  a1 = std::max(a1, w.awareness_floor);
  a2 = std::max(a2, w.awareness_floor);
  return w.alpha_clearance * (c1 / c2) + w.alpha_awareness * (a2 / a1);
}

}  // namespace

Cost Cost::of(double weighted_clearance, double deviation) {
  return {single(weighted_clearance), single(deviation), 1};
}

Cost Cost::identity() { return {neutral(Sense::Maximize), neutral(Sense::Minimize), 0}; }

Cost Cost::worst() { return of(0.0, std::numbers::pi); }

Cost worstOf(const Cost& a, const Cost& b) {
  return {worstValue(Sense::Maximize, a.clearance, b.clearance), worstValue(Sense::Minimize, a.awareness, b.awareness),
          a.segments + b.segments};
}

Cost extend(const Cost& path, const Cost& next) {
  return {extendValue(Sense::Maximize, path.clearance, next.clearance),
          extendValue(Sense::Minimize, path.awareness, next.awareness), path.segments + next.segments};
}

double g(const Cost& v1, const Cost& v2, const CostWeights& weights) {
  assert(!v1.empty() && !v2.empty());
  const auto [c1, c2] = compared(v1.clearance, v2.clearance, weights.use_layer2);
  const auto [a1, a2] = compared(v1.awareness, v2.awareness, weights.use_layer2);
  return gOf(c1, a1, c2, a2, weights);
}

bool preferred(const Cost& v1, const Cost& v2, const CostWeights& weights) {
  return g(v1, v2, weights) > g(v2, v1, weights);
}

bool preferredOnLayer1(const Cost& v1, const Cost& v2, const CostWeights& weights) {
  const double a = gOf(v1.clearance.layer1, v1.awareness.layer1, v2.clearance.layer1, v2.awareness.layer1, weights);
  const double b = gOf(v2.clearance.layer1, v2.awareness.layer1, v1.clearance.layer1, v1.awareness.layer1, weights);
  return a > b;
}

double scalarKey(const Cost& v, const Cost& reference, const CostWeights& weights) {
  return gOf(v.clearance.layer1, v.awareness.layer1, reference.clearance.layer1, reference.awareness.layer1, weights);
}

}  // namespace safeplan
