#include "safeplan/safety/path_cost.hpp"

#include <limits>
#include <stdexcept>

namespace safeplan {

struct CostWorkspace::Data {
  explicit Data(const SegmentClearance& c)
      : clearance(c.makeWorkspace()), distance(c.engine().makeWorkspace()),
        kinematics(c.engine().model(), c.engine().group(), c.engine().referenceConfiguration()) {}
  std::unique_ptr<ClearanceWorkspace> clearance;
  std::unique_ptr<DistanceWorkspace> distance;
  GroupKinematics kinematics;
  DistanceReport report;
};

CostWorkspace::CostWorkspace(const SegmentClearance& clearance) : data_(std::make_unique<Data>(clearance)) {}
CostWorkspace::~CostWorkspace() = default;

CostEvaluator::CostEvaluator(const SegmentClearance& clearance, const SegmentAwareness& awareness)
    : clearance_(clearance), awareness_(awareness) {}

std::unique_ptr<CostWorkspace> CostEvaluator::makeWorkspace() const { return std::make_unique<CostWorkspace>(clearance_); }

Cost CostEvaluator::stateCost(const double* q, CostWorkspace& ws) const {
  return Cost::of(stateClearance(q, ws), awareness_.state(q, ws.data().kinematics));
}

double CostEvaluator::stateClearance(const double* q, CostWorkspace& ws) const {
  CostWorkspace::Data& d = ws.data();
  const DistanceEngine& engine = clearance_.engine();
  engine.obstacleDistances(q, clearance_.options().model, *d.distance, d.report);
  // The most dangerous pair is the one with the smallest weighted distance (paper §4.2).
  double weighted = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < engine.linkSlots().size(); ++s) {
    for (std::size_t o = 0; o < engine.obstacles().size(); ++o) {
      weighted = std::min(weighted, d.report.distance(s, o) * engine.obstacles()[o].weight);
    }
  }
  return weighted;
}

bool CostEvaluator::stateValid(const double* q, CostWorkspace& ws) const {
  const DistanceEngine& engine = clearance_.engine();
  const JointGroup& group = engine.group();
  for (std::size_t j = 0; j < group.dof(); ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    if (!(q[j] >= group.lowerLimits()[e] && q[j] <= group.upperLimits()[e])) return false;
  }
  CostWorkspace::Data& d = ws.data();
  if (engine.selfCollision(q, *d.distance)) return false;
  // Most states are far from every obstacle: the sphere trees prove that at a fraction of the
  // cost of every pair's distance (issue 15); only a state they cannot prove free is measured.
  const DistanceModel model = clearance_.options().model;
  if (model == DistanceModel::Spheres && engine.provesObstaclesApart(q, *d.distance)) return true;
  engine.obstacleDistances(q, model, *d.distance, d.report);
  return !d.report.in_collision;
}

SegmentCost CostEvaluator::segmentValidity(const double* qa, const double* qb, CostWorkspace& ws) const {
  CostWorkspace::Data& d = ws.data();
  SegmentCost out;
  out.clearance = clearance_.evaluate(qa, qb, *d.clearance);
  if (out.clearance.collision) return out;
  if (!clearance_.selfCollisionFree(qa, qb, *d.clearance)) {
    out.self_collision = true;
    return out;
  }
  out.valid = true;
  out.cost = Cost::of(out.clearance.weighted_clearance, 0.0);
  return out;
}

bool CostEvaluator::segmentFree(const double* qa, const double* qb, CostWorkspace& ws) const {
  CostWorkspace::Data& d = ws.data();
  return clearance_.obstacleFree(qa, qb, *d.clearance) && clearance_.selfCollisionFree(qa, qb, *d.clearance);
}

double CostEvaluator::segmentClearance(const double* qa, const double* qb, CostWorkspace& ws) const {
  const ClearanceResult r = clearance_.evaluate(qa, qb, *ws.data().clearance);
  return r.collision ? 0.0 : r.weighted_clearance;
}

double CostEvaluator::segmentAwareness(const double* qa, const double* qb, CostWorkspace& ws) const {
  return awareness_.segment(qa, qb, ws.data().kinematics);
}

SegmentCost CostEvaluator::segmentCost(const double* qa, const double* qb, CostWorkspace& ws) const {
  SegmentCost out = segmentValidity(qa, qb, ws);
  if (out.valid) out.cost = Cost::of(out.clearance.weighted_clearance, segmentAwareness(qa, qb, ws));
  return out;
}

PathCost CostEvaluator::pathCost(const std::vector<Eigen::VectorXd>& waypoints, CostWorkspace& ws) const {
  const auto dof = static_cast<Eigen::Index>(clearance_.engine().group().dof());
  PathCost out;
  for (const auto& q : waypoints) {
    if (q.size() != dof) throw std::invalid_argument("a waypoint has " + std::to_string(q.size()) + " values, the group has " + std::to_string(dof) + " joints");
    out.states.push_back(stateCost(q.data(), ws));
  }
  out.valid = true;
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    out.segments.push_back(segmentCost(waypoints[i].data(), waypoints[i + 1].data(), ws));
    const SegmentCost& s = out.segments.back();
    if (!s.valid) {
      if (out.valid) out.first_invalid_segment = static_cast<int>(i);
      out.valid = false;
      continue;
    }
    out.total = extend(out.total, s.cost);  // Eq. 7
  }
  return out;
}

Cost costFromGoal(const PathCost& cost) {
  Cost out = Cost::identity();
  for (auto it = cost.segments.rbegin(); it != cost.segments.rend(); ++it) {
    if (it->valid) out = extend(out, it->cost);  // Eq. 7, goal first
  }
  return out;
}

}  // namespace safeplan
