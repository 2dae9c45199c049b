#include "safeplan/humans/awareness.hpp"

#include <algorithm>
#include <stdexcept>

namespace safeplan::humans {

double awarenessDeviation(const Eigen::Vector3d& head, const Eigen::Vector3d& gaze, const Eigen::Vector3d& end_effector,
                          double threshold) {
  // gazeDeviation is the planner's hot path and checks nothing; a NaN here would come back
  // as a NaN cost, and a zero gaze as an arbitrary angle.
  if (!head.allFinite() || !gaze.allFinite() || !end_effector.allFinite()) {
    throw std::invalid_argument("awarenessDeviation: head, gaze and end effector must be finite");
  }
  if (!(threshold > 0.0)) throw std::invalid_argument("awarenessDeviation: the threshold must be positive");
  if (gaze.squaredNorm() == 0.0) throw std::invalid_argument("awarenessDeviation: the gaze must not be zero");
  return gazeDeviation(Viewer{{}, head, gaze}, end_effector, threshold);
}

double awarenessDeviation(const HumanModel& human, const Eigen::Vector3d& end_effector, double threshold) {
  return awarenessDeviation(human.headCentre(), human.gazeDirection(), end_effector, threshold);
}

double worstAwarenessDeviation(std::span<const HumanModel> humans, const Eigen::Vector3d& end_effector,
                               double threshold) {
  double worst = 0.0;
  for (const HumanModel& human : humans) worst = std::max(worst, awarenessDeviation(human, end_effector, threshold));
  return worst;
}

Viewer viewerOf(const HumanModel& human) { return Viewer{human.name(), human.headCentre(), human.gazeDirection()}; }

std::vector<Viewer> viewersOf(std::span<const HumanModel> humans) {
  std::vector<Viewer> out;
  out.reserve(humans.size());
  for (const HumanModel& human : humans) out.push_back(viewerOf(human));
  return out;
}

}  // namespace safeplan::humans
