#pragma once
// Motion bounds of links along straight joint-space segments (paper Appendix A, Eq. 10).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/collision/sphere_cover.hpp"

namespace safeplan {

/// Appends, for every joint of `group` (group order), the coefficient R_j such that every
/// point of the spheres `spheres` (in the frame of link `link`) moves by at most
/// sum_j R_j |qb_j - qa_j| along the segment from qa to qb, and by at most t times that up
/// to q(t) = qa + t (qb - qa). A point is a sphere of radius 0. The derivation is in
/// motion_bound.cpp.
void appendMotionCoefficients(const RobotModel& model, const JointGroup& group, int link,
                              const std::vector<LocalSphere>& spheres, std::vector<double>& out);

/// Eq. 10's lambda from such coefficients (`dof` of them, group order): the bound
/// sum_j R_j |qb_j - qa_j| on how far the points move from qa to qb.
inline double motionBound(const double* coefficients, const double* qa, const double* qb, std::size_t dof) {
  double bound = 0.0;
  for (std::size_t j = 0; j < dof; ++j) bound += coefficients[j] * std::abs(qb[j] - qa[j]);
  return bound;
}

/// Eq. 10 sharpened by the configurations at the segment's ends (issue 15). Eq. 10 bounds a
/// point's distance to joint j's axis by R_j, its largest value over all configurations, which
/// for a roll joint (Baxter's e0, w0, w2: the axis runs along the limb) is the whole limb's
/// length though the point may lie next to the axis. Along q(t) = qa + t (qb - qa) a point's
/// speed is at most sum_j |dq_j| r_j(t) (motion_bound.cpp), with r_j(t) its distance to j's
/// axis; that changes only as the joints distal to j move it in j's frame, so
///   r_j(t) <= r_j(0) + t sum_{k distal to j} R_k |dq_k|,
/// and likewise from qb. Integrated over [ta, tb], the path any point travels is at most
///   (tb - ta) min(lambda, A_a + G (ta + tb) / 2, A_b + G (1 - (ta + tb) / 2)),
/// A_a = sum_j |dq_j| r_j(qa), A_b the same at qb, G = sum_j |dq_j| sum_{k distal} R_k |dq_k|,
/// lambda Eq. 10's. A bound on the path, not only on the displacement, so Eq. 10's proof
/// (eta_a + eta_b > travel over the interval) holds on every sub-interval with its own value.
struct SegmentTravel {
  double from_a = 0.0;  ///< [m] A_a
  double from_b = 0.0;  ///< [m] A_b
  double growth = 0.0;  ///< [m] G
  double lambda = 0.0;  ///< [m] Eq. 10's bound over the whole segment
  /// [m] An upper bound on the length of the path any point travels while t runs over
  /// [ta, tb] (0 <= ta <= tb <= 1).
  double over(double ta, double tb) const {
    const double mid = 0.5 * (ta + tb);
    return (tb - ta) * std::min({lambda, from_a + growth * mid, from_b + growth * (1.0 - mid)});
  }
  /// [m] The largest of the speed bounds min(lambda, A_a + G t, A_b + G (1 - t)) over
  /// t in [0, 1] (per unit of t): no point travels farther than h times this on any interval
  /// of length h, so n = ceil(peak / r) equal intervals keep every point within r per interval.
  double peakSpeed() const {
    // An increasing and a decreasing line: the minimum is largest where they cross.
    const double t = growth > 0.0 ? std::clamp((from_b - from_a + growth) / (2.0 * growth), 0.0, 1.0) : 0.5;
    return std::min({lambda, from_a + growth * t, from_b + growth * (1.0 - t)});
  }
};

/// The group's joints as a tree: distal[begin[j], begin[j + 1]) are the group joints whose
/// child links joint j moves (j itself excluded), so that a point's distance to j's axis
/// changes only as they move.
struct JointTree {
  std::vector<std::uint32_t> begin, distal;
};
JointTree makeJointTree(const RobotModel& model, const JointGroup& group);

/// A group joint's axis at some configuration, in the root frame: a unit direction and a
/// point on it (its child link's origin); a prismatic joint has no lever (see lever()).
struct JointAxis {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ(), origin = Eigen::Vector3d::Zero();
  bool prismatic = false;
};

/// The group's joint axes at fk's configuration, in group order (`axes` holds group.dof()).
void jointAxes(const GroupKinematics& fk, JointAxis* axes);

/// The r(j) of leverSum() for a sphere (centre in the root frame, radius; a point has radius
/// 0) at the axes' configuration: its farthest distance from the axis, at most Eq. 10's
/// coefficient R_j; R_j itself for a prismatic joint (every point moves by its displacement)
/// or where R_j <= 0 (the joint does not move it).
inline double lever(const JointAxis& axis, const Eigen::Vector3d& centre, double radius, double coefficient) {
  if (coefficient <= 0.0 || axis.prismatic) return coefficient;
  return std::min((centre - axis.origin).cross(axis.direction).norm() + radius, coefficient);
}

/// SegmentTravel's A at one end: sum_j min(r(j), R_j) |dq_j| from Eq. 10's coefficients R
/// (`dof` of them) and the axis distances r(j) there (read only where R_j > 0).
template <class AxisDistance>
double leverSum(const double* coefficients, AxisDistance r, const double* qa, const double* qb, std::size_t dof) {
  double sum = 0.0;
  for (std::size_t j = 0; j < dof; ++j) {
    if (coefficients[j] > 0.0) sum += std::min(r(j), coefficients[j]) * std::abs(qb[j] - qa[j]);
  }
  return sum;
}

/// SegmentTravel without its ends' terms: lambda and G, which need no configuration.
inline SegmentTravel segmentTravelBase(const double* coefficients, const JointTree& tree, const double* qa,
                                       const double* qb, std::size_t dof) {
  SegmentTravel t;
  for (std::size_t j = 0; j < dof; ++j) {
    if (coefficients[j] <= 0.0) continue;
    const double dq = std::abs(qb[j] - qa[j]);
    t.lambda += coefficients[j] * dq;
    double distal = 0.0;
    for (std::uint32_t i = tree.begin[j]; i < tree.begin[j + 1]; ++i) {
      const std::uint32_t k = tree.distal[i];
      distal += coefficients[k] * std::abs(qb[k] - qa[k]);
    }
    t.growth += dq * distal;
  }
  return t;
}

/// SegmentTravel from Eq. 10's coefficients R and the axis distances at the ends, r_a(j) and
/// r_b(j) (each at most R_j; read only where R_j > 0).
template <class AxisDistanceA, class AxisDistanceB>
SegmentTravel segmentTravel(const double* coefficients, AxisDistanceA r_a, AxisDistanceB r_b, const JointTree& tree,
                            const double* qa, const double* qb, std::size_t dof) {
  SegmentTravel t = segmentTravelBase(coefficients, tree, qa, qb, dof);
  t.from_a = leverSum(coefficients, r_a, qa, qb, dof);
  t.from_b = leverSum(coefficients, r_b, qa, qb, dof);
  return t;
}

}  // namespace safeplan
