// Blends that keep the plan's clearance (issue 14): a corner whose arc would cut toward an
// obstacle gets a smaller blend, the arc it keeps is as clear as the path (less the margin)
// when measured state by state along it, and corners far from everything keep the blend asked.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "safeplan/model/blended_path.hpp"
#include "safeplan/safety/blend_clearance.hpp"
#include "ball_scene.hpp"

namespace safeplan {
namespace {

using test::q7;

// The smallest weighted clearance of the states along the arc(s) of the curve, every 1e-4 rad.
double sampledArcClearance(const BlendedPath& curve, const CostEvaluator& evaluator, CostWorkspace& ws) {
  double lowest = std::numeric_limits<double>::infinity();
  Eigen::VectorXd q, dq, ddq;
  for (std::size_t p = 0; p < curve.pieces().size(); ++p) {
    const auto& piece = curve.pieces()[p];
    if (!piece.arc) continue;
    for (double s = piece.start; s <= piece.start + piece.length; s += 1e-4) {
      curve.evaluate(p, s, q, dq, ddq);
      lowest = std::min(lowest, evaluator.stateClearance(q.data(), ws));
    }
  }
  return lowest;
}

// Over the ball with the shoulder raised: a blend at the top cuts down toward the straight
// way, which goes through the ball.
TEST(BlendClearance, ACornerOverTheBallGetsASmallerBlendThatKeepsThePathsClearance) {
  const test::BallScene s;
  const auto ws = s.evaluator.makeWorkspace();
  const std::vector<Eigen::VectorXd> path{q7(-0.6, -0.55, 0, 0.75, 0, 1.26, 0), q7(0, -1.1, 0, 0.75, 0, 1.26, 0),
                                          q7(0.6, -0.55, 0, 0.75, 0, 1.26, 0)};
  const PathCost cost = s.evaluator.pathCost(path, *ws);
  ASSERT_TRUE(cost.valid);
  const double margin = 0.005, asked = 0.4;
  const double floor = cost.total.clearance.layer1 - margin;
  // The blend asked for would pass below the path's clearance (less the margin).
  ASSERT_LT(sampledArcClearance(BlendedPath(path, asked), s.evaluator, *ws), floor) << "the test needs a corner that matters";

  const BlendLimits limits = limitBlends(path, cost, asked, margin, s.evaluator, *ws);
  ASSERT_EQ(limits.deviations.size(), 3u);
  EXPECT_EQ(limits.deviations[0], 0.0);
  EXPECT_EQ(limits.deviations[2], 0.0);
  EXPECT_LT(limits.deviations[1], asked);
  EXPECT_EQ(limits.reduced, 1u);
  const BlendedPath kept(path, limits.deviations);
  const double measured = sampledArcClearance(kept, s.evaluator, *ws);
  EXPECT_GE(measured, floor) << "deviation " << limits.deviations[1];
  EXPECT_LE(limits.curve_clearance, measured) << "a lower bound";
  EXPECT_GE(limits.curve_clearance, floor);
  EXPECT_EQ(limits.removed, limits.deviations[1] > 0.0 ? 0u : 1u);
}

// Behind the ball's reach, far from both obstacles: every blend is kept as asked.
TEST(BlendClearance, CornersFarFromEverythingKeepTheBlendAsked) {
  const test::BallScene s;
  const auto ws = s.evaluator.makeWorkspace();
  const std::vector<Eigen::VectorXd> path{q7(-1.0, -0.55, 0, 1.2, 0, 1.0, 0), q7(-0.9, -0.45, 0.1, 1.2, 0, 1.0, 0),
                                          q7(-0.8, -0.55, 0.2, 1.2, 0, 1.0, 0), q7(-0.7, -0.45, 0.1, 1.2, 0, 1.0, 0)};
  const PathCost cost = s.evaluator.pathCost(path, *ws);
  ASSERT_TRUE(cost.valid);
  const BlendLimits limits = limitBlends(path, cost, 0.05, 0.005, s.evaluator, *ws);
  EXPECT_EQ(limits.deviations, (std::vector<double>{0.0, 0.05, 0.05, 0.0}));
  EXPECT_EQ(limits.reduced, 0u);
  EXPECT_GE(limits.curve_clearance, cost.total.clearance.layer1 - 0.005);

  EXPECT_THROW(limitBlends(path, cost, -1.0, 0.005, s.evaluator, *ws), std::invalid_argument);
  EXPECT_THROW(limitBlends(path, cost, 0.05, std::numeric_limits<double>::quiet_NaN(), s.evaluator, *ws),
               std::invalid_argument);
  EXPECT_THROW(limitBlends({path[0], path[1]}, cost, 0.05, 0.005, s.evaluator, *ws), std::invalid_argument);
}

}  // namespace
}  // namespace safeplan
