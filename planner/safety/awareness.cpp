#include "safeplan/safety/awareness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "safeplan/collision/motion_bound.hpp"
#include "safeplan/model/configuration.hpp"

namespace safeplan {
namespace {
constexpr Eigen::Index kMaxDof = 32;
constexpr std::size_t kMaxTips = 8;
using Configuration = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;

// The tip's distance from the viewer's head and its gaze deviation there, threshold ignored.
// One out-of-line function for every caller, so that state() and segment() get the same
// numbers to the last bit (inlined, the compiler may fuse multiply-adds differently at each
// site, and segment() relies on giving state()'s value exactly).
struct Sight {
  double distance, angle;
};
[[gnu::noinline]] Sight sight(const Viewer& viewer, const Eigen::Vector3d& end_effector) {
  const Eigen::Vector3d to_effector = end_effector - viewer.head;
  const Eigen::Vector3d gaze = viewer.gaze.normalized();
  // atan2 of |cross| and dot is accurate at all angles (acos loses precision near 0 and pi).
  return {to_effector.norm(), std::atan2(gaze.cross(to_effector).norm(), gaze.dot(to_effector))};
}
bool sees(const Sight& s, double threshold) { return s.distance <= threshold && s.distance >= 1e-12; }
}  // namespace

double gazeDeviation(const Viewer& viewer, const Eigen::Vector3d& end_effector, double threshold) {
  const Sight s = sight(viewer, end_effector);
  return sees(s, threshold) ? s.angle : 0.0;
}

double worstGazeDeviation(const std::vector<Viewer>& viewers, const Eigen::Vector3d& end_effector, double threshold) {
  double worst = 0.0;
  for (const Viewer& v : viewers) worst = std::max(worst, gazeDeviation(v, end_effector, threshold));
  return worst;
}

SegmentAwareness::SegmentAwareness(const RobotModel& model, const JointGroup& group, std::vector<Viewer> viewers,
                                   AwarenessOptions options)
    : model_(model), group_(group), viewers_(std::move(viewers)), options_(options) {
  if (!(options_.threshold > 0.0)) throw std::invalid_argument("awareness threshold must be a positive distance");
  // A floor: a segment is sampled every `resolution` of end-effector travel, so the work grows
  // as 1 / resolution (at 1e-9 m, plan --time 0.5 ran past 40 s; issue 13, item 9).
  if (!(options_.resolution >= kSmallestAwarenessResolution) || !std::isfinite(options_.resolution)) {
    throw std::invalid_argument("awareness resolution must be a distance of at least 0.001 m");
  }
  for (const Viewer& v : viewers_) {
    if (!(v.gaze.norm() > 0.0)) throw std::invalid_argument("viewer '" + v.name + "' has a zero gaze direction");
  }
  if (static_cast<Eigen::Index>(group_.dof()) > kMaxDof) throw std::invalid_argument("SegmentAwareness supports up to 32 joints");
  if (group_.tipLinkIndices().size() > kMaxTips) throw std::invalid_argument("SegmentAwareness supports up to 8 tips");
  for (int tip : group_.tipLinkIndices()) {
    appendMotionCoefficients(model_, group_, tip, {LocalSphere{}}, tip_motion_);  // the tip's origin
  }
  joint_tree_ = makeJointTree(model_, group_);
}

double SegmentAwareness::state(const double* q, GroupKinematics& fk) const {
  if (viewers_.empty()) return 0.0;
  fk.setConfiguration(q);
  double worst = 0.0;
  for (int tip : group_.tipLinkIndices()) {
    worst = std::max(worst, worstGazeDeviation(viewers_, fk.rootTLink(tip).translation(), options_.threshold));
  }
  return worst;
}

void SegmentAwareness::tipLevers(const double* qa, const double* qb, const GroupKinematics& fk, double* lever) const {
  const std::size_t dof = group_.dof();
  JointAxis axes[kMaxDof];
  jointAxes(fk, axes);
  const auto& tips = group_.tipLinkIndices();
  for (std::size_t t = 0; t < tips.size(); ++t) {
    const Eigen::Vector3d p = fk.rootTLink(tips[t]).translation();
    const double* coefficients = tip_motion_.data() + t * dof;
    lever[t] = leverSum(
        coefficients, [&](std::size_t j) { return safeplan::lever(axes[j], p, 0.0, coefficients[j]); }, qa, qb, dof);
  }
}

std::size_t SegmentAwareness::intervalsFrom(const SegmentTravel* travel) const {
  double speed = 0.0;  // the peak speed bound of the fastest tip
  for (std::size_t t = 0; t < group_.tipLinkIndices().size(); ++t) speed = std::max(speed, travel[t].peakSpeed());
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(speed / options_.resolution)));
}

void SegmentAwareness::ends(const double* qa, const double* qb, GroupKinematics& fk, SegmentTravel* travel,
                            Eigen::Vector3d* at_a, Eigen::Vector3d* at_b) const {
  const auto& tips = group_.tipLinkIndices();
  const std::size_t dof = group_.dof();
  double lever_a[kMaxTips], lever_b[kMaxTips];
  fk.setConfiguration(qa);
  tipLevers(qa, qb, fk, lever_a);
  for (std::size_t t = 0; t < tips.size(); ++t) at_a[t] = fk.rootTLink(tips[t]).translation();
  fk.setConfiguration(qb);
  tipLevers(qa, qb, fk, lever_b);
  for (std::size_t t = 0; t < tips.size(); ++t) at_b[t] = fk.rootTLink(tips[t]).translation();
  for (std::size_t t = 0; t < tips.size(); ++t) {
    travel[t] = segmentTravelBase(tip_motion_.data() + t * dof, joint_tree_, qa, qb, dof);
    travel[t].from_a = lever_a[t];
    travel[t].from_b = lever_b[t];
  }
}

std::size_t SegmentAwareness::intervals(const double* qa, const double* qb, GroupKinematics& fk) const {
  SegmentTravel travel[kMaxTips];
  Eigen::Vector3d at_a[kMaxTips], at_b[kMaxTips];
  ends(qa, qb, fk, travel, at_a, at_b);
  return intervalsFrom(travel);
}

namespace {
// What one sample of a segment tells about the samples near it, per tip: the largest gaze
// deviation, threshold ignored, over the viewers the tip could come within the threshold of
// anywhere on the segment (its distance now less the tip's travel over the whole segment),
// and the distance from the tip to the nearest of their heads; angle -1 when there is none.
struct TipView {
  double angle, distance;
};

// The sample's value (state()'s) and its views, from the tips' positions there (root frame).
double view(const std::vector<Viewer>& viewers, const Eigen::Vector3d* tip_position, std::size_t tips,
            const SegmentTravel* travel, double threshold, TipView* views) {
  double value = 0.0;
  for (std::size_t t = 0; t < tips; ++t) {
    const Eigen::Vector3d& p = tip_position[t];
    const double reach = threshold + travel[t].over(0.0, 1.0);
    TipView v{-1.0, std::numeric_limits<double>::infinity()};
    for (const Viewer& viewer : viewers) {
      const Sight sn = sight(viewer, p);
      if (sn.distance > reach) continue;
      v.angle = std::max(v.angle, sn.angle);
      v.distance = std::min(v.distance, sn.distance);
      if (sees(sn, threshold)) value = std::max(value, sn.angle);  // gazeDeviation()'s
    }
    views[t] = v;
  }
  return value;
}

// An upper bound on every sample's value strictly between samples at ta and tb: a tip whose
// path from an end is at most D (its travel over [ta, tb]) turns a viewer's gaze deviation by
// at most asin(D / r) from that end, r the head's distance there (a point within D of one at
// distance r > D is seen from the head at most that angle away), and none beyond the
// threshold sees it at all. Each end gives a bound; the smaller counts.
double interiorBound(const TipView* va, const TipView* vb, const SegmentTravel* travel, std::size_t tips, double ta,
                     double tb) {
  auto from = [](const TipView& v, double path) {
    constexpr double kPi = std::numbers::pi;
    if (v.angle < 0.0) return 0.0;
    if (path >= v.distance) return kPi;
    return std::min(kPi, v.angle + std::asin(path / v.distance));
  };
  double bound = 0.0;
  for (std::size_t t = 0; t < tips; ++t) {
    const double path = travel[t].over(ta, tb);
    bound = std::max(bound, std::min(from(va[t], path), from(vb[t], path)));
  }
  return bound;
}
}  // namespace

double SegmentAwareness::segment(const double* qa, const double* qb, GroupKinematics& fk) const {
  if (viewers_.empty()) return 0.0;
  const std::size_t dof = group_.dof();
  const auto& tips = group_.tipLinkIndices();
  // The ends exactly, not by interpolation, and with them the tips' travels.
  SegmentTravel travel[kMaxTips];
  Eigen::Vector3d at_a[kMaxTips], at_b[kMaxTips], at_m[kMaxTips];
  ends(qa, qb, fk, travel, at_a, at_b);
  const std::size_t n = intervalsFrom(travel);
  TipView view_a[kMaxTips], view_b[kMaxTips];
  double worst = view(viewers_, at_a, tips.size(), travel, options_.threshold, view_a);
  worst = std::max(worst, view(viewers_, at_b, tips.size(), travel, options_.threshold, view_b));
  // The worst over samples i / n, i = 0 .. n, as if each were evaluated: an interval of samples
  // whose interior's bound (interiorBound()) is not above the worst found is left out, so the
  // result is the same number (the margin covers the bound's rounding), at fewer kinematics.
  constexpr double kMargin = 1e-12;
  Configuration q(static_cast<Eigen::Index>(dof));  // fixed capacity: no heap allocation
  auto refine = [&](auto& self, std::size_t i, std::size_t j, const TipView* vi, const TipView* vj) -> void {
    if (j - i < 2) return;
    const double ti = static_cast<double>(i) / static_cast<double>(n), tj = static_cast<double>(j) / static_cast<double>(n);
    if (interiorBound(vi, vj, travel, tips.size(), ti, tj) + kMargin <= worst) return;
    const std::size_t m = i + (j - i) / 2;
    interpolate(qa, qb, static_cast<double>(m) / static_cast<double>(n), dof, q.data());
    fk.setConfiguration(q.data());
    for (std::size_t t = 0; t < tips.size(); ++t) at_m[t] = fk.rootTLink(tips[t]).translation();
    TipView vm[kMaxTips];
    worst = std::max(worst, view(viewers_, at_m, tips.size(), travel, options_.threshold, vm));
    self(self, i, m, vi, vm);
    self(self, m, j, vm, vj);
  };
  refine(refine, 0, n, view_a, view_b);
  return worst;
}

}  // namespace safeplan
