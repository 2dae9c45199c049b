#pragma once
// Human awareness (paper §4.3, Fig. 4): keep the end effector in people's field of view.
// The deviation of one person is the angle between their gaze direction and the vector
// from their head to the end effector; it counts as fulfilled (0) when the end effector is
// farther than a threshold from the head. The objective is the worst over the people (and
// over the group's tips), and along a segment the worst over its states.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "safeplan/collision/motion_bound.hpp"
#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/model/robot_model.hpp"

namespace safeplan {

/// A person watching: head centre and unit gaze direction, both in the robot root frame.
struct Viewer {
  std::string name;
  Eigen::Vector3d head = Eigen::Vector3d::Zero();
  Eigen::Vector3d gaze = Eigen::Vector3d::UnitX();
};

/// [m] The finest awareness sampling accepted: a segment is sampled every `resolution` of
/// end-effector travel (issue 13, item 9).
inline constexpr double kSmallestAwarenessResolution = 1e-3;

struct AwarenessOptions {
  double threshold = 2.0;    ///< [m] beyond this head-end-effector distance the criterion is met
  double resolution = 0.02;  ///< [m] end-effector travel between the states checked on a segment
};

/// Deviation [rad, 0..pi] of one viewer for an end effector at `end_effector` (root frame).
/// 0 beyond `threshold`, and 0 when the end effector is at the head centre (no direction;
/// that state is a collision the clearance objective rules out).
double gazeDeviation(const Viewer& viewer, const Eigen::Vector3d& end_effector, double threshold);

/// The worst deviation over the viewers; 0 without viewers.
double worstGazeDeviation(const std::vector<Viewer>& viewers, const Eigen::Vector3d& end_effector, double threshold);

class SegmentAwareness {
 public:
  /// `model` and `group` must outlive this; the end effectors are the group's tip links.
  /// Throws std::invalid_argument for a non-positive threshold or resolution.
  SegmentAwareness(const RobotModel& model, const JointGroup& group, std::vector<Viewer> viewers,
                   AwarenessOptions options = {});

  /// Worst deviation at one state (over viewers and tips). Uses `fk` as scratch.
  double state(const double* q, GroupKinematics& fk) const;
  /// Worst deviation over the states of the segment spaced by at most `resolution` of
  /// end-effector travel (the tips' travel bound, Eq. 10 sharpened by the ends:
  /// SegmentTravel::peakSpeed()), both ends included: the same number as state() at every
  /// one of them gives, though the states whose deviation a bound shows cannot exceed the
  /// worst found are not evaluated. Uses `fk` as scratch.
  double segment(const double* qa, const double* qb, GroupKinematics& fk) const;
  /// How many equal intervals segment() divides [qa, qb] into: no tip travels farther than
  /// `resolution` on any of them. Uses `fk` as scratch (the kinematics of both ends).
  std::size_t intervals(const double* qa, const double* qb, GroupKinematics& fk) const;

  const std::vector<Viewer>& viewers() const { return viewers_; }
  const AwarenessOptions& options() const { return options_; }

 private:
  const RobotModel& model_;
  const JointGroup& group_;
  std::vector<Viewer> viewers_;
  AwarenessOptions options_;
  // The tips' travel at one end (A of SegmentTravel, fk at that end), into lever[t].
  void tipLevers(const double* qa, const double* qb, const GroupKinematics& fk, double* lever) const;
  // The kinematics of both ends: the tips' travels along qa -> qb (Eq. 10 sharpened by the
  // ends) and their positions at qa and qb (root frame); and the intervals the travels ask for.
  void ends(const double* qa, const double* qb, GroupKinematics& fk, SegmentTravel* travel, Eigen::Vector3d* at_a,
            Eigen::Vector3d* at_b) const;
  std::size_t intervalsFrom(const SegmentTravel* travel) const;
  std::vector<double> tip_motion_;  // motion coefficients, one row of dof per tip
  JointTree joint_tree_;
};

}  // namespace safeplan
