#include "safeplan/model/blended_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace safeplan {
namespace {

// Below this angle between two segments [rad] the waypoint is taken as on a straight line
// (no blend); within it of pi as a reversal (a cusp: no arc turns back on itself).
constexpr double kStraightAngle = 1e-9;

BlendedPath::Piece straightPiece(const Eigen::VectorXd& from, const Eigen::VectorXd& to, double start) {
  BlendedPath::Piece p;
  p.start = start;
  p.length = (to - from).norm();
  p.origin = from;
  p.direction = (to - from) / p.length;
  return p;
}

// The angle between unit vectors a and b, accurate at small angles too (acos(a . b) is not:
// near 1 it rounds an angle of 1e-8 to 0 or 1.5e-8).
double angleBetween(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double along = a.dot(b);
  return std::atan2((b - along * a).norm(), along);
}

// An arc's point at `angle` [rad] from its beginning, the one formula of BlendedPath::Piece:
// 1 - cos(angle) as 2 sin^2(angle / 2), no cancellation at small angles. No allocation once
// `q` is sized.
void arcPoint(const BlendedPath::Piece& p, double angle, Eigen::VectorXd& q) {
  const double half = std::sin(0.5 * angle);
  q = p.origin + p.radius * (std::sin(angle) * p.y + 2.0 * half * half * p.x);
}

}  // namespace

BlendedPath::BlendedPath(const std::vector<Eigen::VectorXd>& waypoints, double max_deviation)
    : BlendedPath(waypoints, std::vector<double>(waypoints.size(), max_deviation)) {}

BlendedPath::BlendedPath(const std::vector<Eigen::VectorXd>& waypoints, const std::vector<double>& deviations) {
  if (waypoints.empty()) throw std::invalid_argument("blended path: no waypoint");
  if (deviations.size() != waypoints.size()) {
    throw std::invalid_argument("blended path: " + std::to_string(deviations.size()) + " deviations for " +
                                std::to_string(waypoints.size()) + " waypoints");
  }
  const Eigen::Index n = waypoints.front().size();
  std::vector<Eigen::VectorXd> q;  // without consecutive repeats
  std::vector<double> deviation;
  std::vector<std::size_t> given;  // the index in `waypoints` of each of q
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (waypoints[i].size() != n || !waypoints[i].allFinite()) {
      throw std::invalid_argument("blended path: waypoint " + std::to_string(i) + " is not " + std::to_string(n) +
                                  " finite values");
    }
    if (!(deviations[i] >= 0.0) || !std::isfinite(deviations[i])) {
      throw std::invalid_argument("blended path: the blend deviation must be finite and >= 0");
    }
    if (q.empty() || (waypoints[i] - q.back()).norm() > 0.0) {
      q.push_back(waypoints[i]);
      deviation.push_back(deviations[i]);
      given.push_back(i);
    }
  }
  first_ = q.front();
  if (q.size() == 1) return;

  // l_i at each waypoint (0 at the ends and wherever no arc is made), then the pieces.
  std::vector<double> l(q.size(), 0.0);
  for (std::size_t i = 1; i + 1 < q.size(); ++i) {
    const Eigen::VectorXd in = (q[i] - q[i - 1]).normalized(), out = (q[i + 1] - q[i]).normalized();
    const double alpha = angleBetween(in, out);
    if (alpha < kStraightAngle || alpha > M_PI - kStraightAngle || deviation[i] == 0.0) continue;
    l[i] = std::min({0.5 * (q[i] - q[i - 1]).norm(), 0.5 * (q[i + 1] - q[i]).norm(),
                     deviation[i] * std::sin(0.5 * alpha) / (1.0 - std::cos(0.5 * alpha))});
  }
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < q.size(); ++i) {
    const Eigen::VectorXd y = (q[i + 1] - q[i]).normalized();
    const Eigen::VectorXd from = q[i] + l[i] * y, to = q[i + 1] - l[i + 1] * y;
    if ((to - from).norm() > 0.0) {
      pieces_.push_back(straightPiece(from, to, s));
      blended_waypoint_.push_back(waypoints.size());
      s += pieces_.back().length;
    }
    if (i + 2 == q.size()) break;
    const Eigen::VectorXd next = (q[i + 2] - q[i + 1]).normalized();
    const double alpha = angleBetween(y, next);
    if (l[i + 1] > 0.0) {
      Piece arc;
      arc.arc = true;
      arc.start = s;
      arc.radius = l[i + 1] / std::tan(0.5 * alpha);
      arc.origin = to;
      arc.y = y;
      // The unit normal towards the centre: next's part across y (|.| = sin(alpha)).
      arc.x = (next - next.dot(y) * y).normalized();
      arc.length = arc.radius * alpha;
      pieces_.push_back(arc);
      blended_waypoint_.push_back(given[i + 1]);
      s += arc.length;
    } else if (alpha >= kStraightAngle) {
      stops_.push_back(s);  // a corner without an arc: the trajectory stops here
    }
  }
  length_ = s;
}

std::size_t BlendedPath::pieceAt(double s) const {
  if (pieces_.empty()) return 0;
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s,
                                   [](double v, const Piece& p) { return v < p.start; });
  return it == pieces_.begin() ? 0 : static_cast<std::size_t>(it - pieces_.begin()) - 1;
}

void BlendedPath::evaluate(std::size_t piece, double s, Eigen::VectorXd& q, Eigen::VectorXd& dq,
                           Eigen::VectorXd& ddq) const {
  if (pieces_.empty()) {
    q = first_;
    dq.setZero(first_.size());
    ddq.setZero(first_.size());
    return;
  }
  const Piece& p = pieces_[piece];
  const double local = s - p.start;
  if (!p.arc) {
    q = p.origin + local * p.direction;
    dq = p.direction;
    ddq.setZero(p.direction.size());
    return;
  }
  const double angle = local / p.radius, c = std::cos(angle), sn = std::sin(angle);
  arcPoint(p, angle, q);
  dq = c * p.y + sn * p.x;
  ddq = (c * p.x - sn * p.y) / p.radius;
}

Eigen::VectorXd BlendedPath::Piece::pointAt(double local) const {
  if (!arc) return origin + local * direction;
  Eigen::VectorXd q(origin.size());
  arcPoint(*this, local / radius, q);
  return q;
}

Eigen::VectorXd BlendedPath::position(double s) const {
  Eigen::VectorXd q, dq, ddq;
  const double clamped = std::clamp(s, 0.0, length_);
  evaluate(pieceAt(clamped), clamped, q, dq, ddq);
  return q;
}

}  // namespace safeplan
