#include "safeplan/safety/cost_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "safeplan/collision/motion_bound.hpp"
#include "safeplan/model/configuration.hpp"
#include "safeplan/model/kinematics.hpp"

namespace safeplan {

std::vector<ProfilePoint> costProfile(const SafetyModel& model, const std::vector<Eigen::VectorXd>& path,
                                      double resolution) {
  if (!(resolution > 0.0)) throw std::invalid_argument("cost profile: the resolution must be a positive distance [m]");
  const JointGroup& group = model.group();
  const std::size_t dof = group.dof();
  for (const Eigen::VectorXd& q : path) {
    if (q.size() != static_cast<Eigen::Index>(dof)) {
      throw std::invalid_argument("cost profile: a waypoint has " + std::to_string(q.size()) + " values, the group has " +
                                  std::to_string(dof) + " joints");
    }
  }
  std::vector<ProfilePoint> out;
  if (path.empty()) return out;
  // Eq. 10 for every tip's origin: bounds on how far each moves along a straight segment.
  // With several tips (both arms) the samples are spaced by the tip that moves farthest, so
  // that no tip moves more than `resolution` between them.
  const std::vector<int>& tips = group.tipLinkIndices();
  std::vector<double> tip_motion;
  for (const int tip : tips) appendMotionCoefficients(model.model(), group, tip, {LocalSphere{}}, tip_motion);
  GroupKinematics fk(model.model(), group, model.engine().referenceConfiguration());
  const auto ws = model.evaluator().makeWorkspace();

  std::vector<Eigen::Vector3d> previous(tips.size(), Eigen::Vector3d::Zero());
  double s = 0.0;
  auto add = [&](const double* q) {
    fk.setConfiguration(q);
    double step = 0.0;  // the travel of the farthest-moving tip since the last sample
    for (std::size_t t = 0; t < tips.size(); ++t) {
      const Eigen::Vector3d p = fk.rootTLink(tips[t]).translation();
      step = std::max(step, (p - previous[t]).norm());
      previous[t] = p;
    }
    if (!out.empty()) s += step;
    const Cost c = model.evaluator().stateCost(q, *ws);  // Eq. 3
    out.push_back({s, c.clearance.layer1, c.awareness.layer1});
  };
  add(path.front().data());
  Eigen::VectorXd q(static_cast<Eigen::Index>(dof));
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double* qa = path[i].data();
    const double* qb = path[i + 1].data();
    double bound = 0.0;
    for (std::size_t t = 0; t < tips.size(); ++t) bound = std::max(bound, motionBound(tip_motion.data() + t * dof, qa, qb, dof));
    const auto n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(bound / resolution)));
    for (std::size_t k = 1; k < n; ++k) {
      interpolate(qa, qb, static_cast<double>(k) / static_cast<double>(n), dof, q.data());  // Eq. 5
      add(q.data());
    }
    add(qb);  // the waypoint itself, not an interpolated copy
  }
  return out;
}

}  // namespace safeplan
