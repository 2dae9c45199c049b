#include "safeplan/safety/awareness.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "safeplan/collision/motion_bound.hpp"
#include "safeplan/model/configuration.hpp"

namespace safeplan {
namespace {
constexpr Eigen::Index kMaxDof = 32;
constexpr std::size_t kMaxTips = 8;
using Configuration = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
}  // namespace

double gazeDeviation(const Viewer& viewer, const Eigen::Vector3d& end_effector, double threshold) {
  const Eigen::Vector3d to_effector = end_effector - viewer.head;
  const double distance = to_effector.norm();
  if (distance > threshold || distance < 1e-12) return 0.0;
  // atan2 of |cross| and dot is accurate at all angles (acos loses precision near 0 and pi).
  const Eigen::Vector3d gaze = viewer.gaze.normalized();
  return std::atan2(gaze.cross(to_effector).norm(), gaze.dot(to_effector));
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

std::size_t SegmentAwareness::intervalsFrom(const double* qa, const double* qb, const double* lever_a,
                                            const double* lever_b) const {
  const std::size_t dof = group_.dof();
  double speed = 0.0;  // the peak speed bound of the fastest tip
  for (std::size_t t = 0; t < group_.tipLinkIndices().size(); ++t) {
    SegmentTravel travel = segmentTravelBase(tip_motion_.data() + t * dof, joint_tree_, qa, qb, dof);
    travel.from_a = lever_a[t];
    travel.from_b = lever_b[t];
    speed = std::max(speed, travel.peakSpeed());
  }
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(speed / options_.resolution)));
}

std::size_t SegmentAwareness::intervals(const double* qa, const double* qb, GroupKinematics& fk) const {
  double lever_a[kMaxTips], lever_b[kMaxTips];
  fk.setConfiguration(qa);
  tipLevers(qa, qb, fk, lever_a);
  fk.setConfiguration(qb);
  tipLevers(qa, qb, fk, lever_b);
  return intervalsFrom(qa, qb, lever_a, lever_b);
}

double SegmentAwareness::segment(const double* qa, const double* qb, GroupKinematics& fk) const {
  if (viewers_.empty()) return 0.0;
  const std::size_t dof = group_.dof();
  // The ends exactly, not by interpolation, and with them the tips' levers there.
  double lever_a[kMaxTips], lever_b[kMaxTips];
  double worst = state(qa, fk);
  tipLevers(qa, qb, fk, lever_a);
  worst = std::max(worst, state(qb, fk));
  tipLevers(qa, qb, fk, lever_b);
  const std::size_t n = intervalsFrom(qa, qb, lever_a, lever_b);
  Configuration q(static_cast<Eigen::Index>(dof));  // fixed capacity: no heap allocation
  for (std::size_t i = 1; i < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n);
    interpolate(qa, qb, t, dof, q.data());
    worst = std::max(worst, state(q.data(), fk));
  }
  return worst;
}

}  // namespace safeplan
