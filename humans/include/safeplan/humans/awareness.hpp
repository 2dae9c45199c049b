#pragma once
// The human-awareness objective (paper §4.3, Fig. 4) for HumanModels: how far the end
// effector is from the centre of a person's field of view.
//
// The planner already defines the deviation (safeplan/awareness.hpp: Viewer, gazeDeviation,
// SegmentAwareness). These functions delegate to it, so that the simulation, the tools and
// the planner cannot disagree on the objective; what they add is the checking of their
// arguments and the bridge from a HumanModel to the planner's Viewer.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "safeplan/safety/awareness.hpp"
#include "safeplan/humans/human_model.hpp"

namespace safeplan::humans {

/// Paper Fig. 4: beyond this head to end-effector distance the criterion counts as fulfilled
/// (the same default as safeplan::AwarenessOptions::threshold).
inline constexpr double kDefaultAwarenessThreshold = 2.0;  // [m]

/// The angle [rad, 0..pi] between `gaze` (any non-zero length) and end_effector - head; 0
/// when |end_effector - head| > threshold. Also 0 when the end effector is at the head centre
/// (closer than 1e-12 m, safeplan::gazeDeviation): the direction is undefined there, and such a
/// state lies deep inside the head sphere, which the clearance objective already rules out;
/// 0 keeps the value finite without counting a collision twice. Throws std::invalid_argument
/// for non-finite inputs, a zero gaze or a threshold not > 0.
double awarenessDeviation(const Eigen::Vector3d& head, const Eigen::Vector3d& gaze, const Eigen::Vector3d& end_effector,
                          double threshold = kDefaultAwarenessThreshold);

/// The same for one person's head centre and gaze.
double awarenessDeviation(const HumanModel& human, const Eigen::Vector3d& end_effector,
                          double threshold = kDefaultAwarenessThreshold);

/// The worst (largest) deviation over everyone: the motion must be seen by all (paper §4.3).
/// 0 when there is nobody.
double worstAwarenessDeviation(std::span<const HumanModel> humans, const Eigen::Vector3d& end_effector,
                               double threshold = kDefaultAwarenessThreshold);

/// The planner's view of a person (name, head centre, gaze), e.g. for SegmentAwareness.
Viewer viewerOf(const HumanModel& human);
std::vector<Viewer> viewersOf(std::span<const HumanModel> humans);

}  // namespace safeplan::humans
