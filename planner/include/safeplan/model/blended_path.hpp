#pragma once
// A joint-space polyline with a circular blend at each inner waypoint (issue 14), the curve
// a trajectory that does not stop at every waypoint follows. The construction is Kunz and
// Stilman's ("Time-Optimal Trajectory Generation for Path Following with Bounded
// Acceleration and Velocity", RSS 2012, §III): at waypoint q_i between the unit directions
// y_i (in) and y_{i+1} (out), at angle alpha, the arc is tangent to both segments at the
// distance l = min(|q_i - q_{i-1}| / 2, |q_{i+1} - q_i| / 2, delta sin(alpha/2) / (1 -
// cos(alpha/2))) from q_i, so that it passes at most delta from the waypoint and never
// takes more than half of a segment; its radius is l / tan(alpha/2).
// The curve is C1 (the tangent is continuous) wherever it blends; it stops, with a cusp,
// where it cannot: a reversal (alpha = pi) or a deviation of 0. Parameterised by arc length
// s [rad] from the first waypoint.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace safeplan {

class BlendedPath {
 public:
  /// One piece of the curve: a straight part or an arc, s in [start, start + length].
  struct Piece {
    bool arc = false;
    double start = 0.0;   ///< [rad] arc length at the piece's beginning
    double length = 0.0;  ///< [rad]
    // Straight: origin + s' direction. Arc, at the angle theta = s'/radius from its beginning
    // `origin`: origin + radius (sin(theta) y + (1 - cos(theta)) x), s' = s - start, y the
    // tangent at the beginning and x the unit normal towards the centre. Written from the
    // beginning, not as centre + radius (cos x + sin y): at a nearly straight waypoint the
    // radius is huge (l / tan(alpha / 2)) and the centre form cancels it to nothing, which
    // once sent a simulated arm's target to 10^7 rad (issue 14's paper batch, run 144).
    Eigen::VectorXd origin, direction;
    Eigen::VectorXd x, y;
    double radius = 0.0;

    /// The point at s' = `local` [rad] from the piece's beginning (the formula extended
    /// beyond the piece). Allocates: for checks, not for the trajectory's inner loop.
    Eigen::VectorXd pointAt(double local) const;
  };

  /// `waypoints`: at least one, all of one size, finite. Consecutive repeats are dropped.
  /// `max_deviation` [rad] >= 0: how far a blend may pass from its waypoint (0: none, the
  /// curve is the polyline and stops at every inner waypoint). Throws std::invalid_argument
  /// otherwise.
  BlendedPath(const std::vector<Eigen::VectorXd>& waypoints, double max_deviation);
  /// The same with a deviation [rad] of its own for each waypoint (`deviations` as many as
  /// the waypoints; those of the first and last are not used), e.g. as limitBlends() chose.
  BlendedPath(const std::vector<Eigen::VectorXd>& waypoints, const std::vector<double>& deviations);

  double length() const { return length_; }
  std::size_t dof() const { return static_cast<std::size_t>(first_.size()); }
  const std::vector<Piece>& pieces() const { return pieces_; }
  /// Arc lengths where the curve has a cusp and a trajectory must stop (0 and length() not
  /// included), increasing.
  const std::vector<double>& stops() const { return stops_; }

  /// For each piece that is an arc, the index (into the waypoints given) of the waypoint it
  /// blends; for a straight piece, the number of waypoints given (none).
  const std::vector<std::size_t>& blendedWaypoint() const { return blended_waypoint_; }

  /// The index of the piece that holds s (clamped to [0, length()]); at a boundary, the
  /// later piece.
  std::size_t pieceAt(double s) const;
  /// q(s), q'(s) = dq/ds (unit length) and q''(s) = d2q/ds2 on piece `piece` (s may lie a
  /// little outside it: the piece's formula extended). No allocation once the outputs are sized.
  void evaluate(std::size_t piece, double s, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const;
  Eigen::VectorXd position(double s) const;

 private:
  Eigen::VectorXd first_;
  std::vector<Piece> pieces_;
  std::vector<double> stops_;
  std::vector<std::size_t> blended_waypoint_;
  double length_ = 0.0;
};

}  // namespace safeplan
