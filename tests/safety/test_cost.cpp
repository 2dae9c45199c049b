// Properties of the bi-objective cost (paper §4.1, §4.4, §5.1.5).
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <random>
#include <vector>

#include "safeplan/safety/cost.hpp"

namespace safeplan {
namespace {

std::vector<Cost> randomCosts(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> clearance(0.0, 0.5), deviation(0.0, std::numbers::pi);
  std::vector<Cost> out;
  for (int i = 0; i < n; ++i) out.push_back(Cost::of(clearance(rng), deviation(rng)));
  return out;
}

bool sameLayer1(const Cost& a, const Cost& b) {
  return a.clearance.layer1 == b.clearance.layer1 && a.awareness.layer1 == b.awareness.layer1;
}

// "Not better" in both objectives, layer 1.
bool noBetter(const Cost& combined, const Cost& part) {
  return combined.clearance.layer1 <= part.clearance.layer1 && combined.awareness.layer1 >= part.awareness.layer1;
}

TEST(Cost, WorstOfIsCommutativeAssociativeAndNeverImproves) {
  std::mt19937_64 rng(1);
  const auto costs = randomCosts(rng, 300);
  for (std::size_t i = 0; i + 2 < costs.size(); ++i) {
    const Cost& a = costs[i];
    const Cost& b = costs[i + 1];
    const Cost& c = costs[i + 2];
    EXPECT_TRUE(sameLayer1(worstOf(a, b), worstOf(b, a)));
    EXPECT_TRUE(sameLayer1(worstOf(worstOf(a, b), c), worstOf(a, worstOf(b, c))));
    EXPECT_TRUE(noBetter(worstOf(a, b), a));
    EXPECT_TRUE(noBetter(worstOf(a, b), b));
    EXPECT_TRUE(sameLayer1(worstOf(Cost::identity(), a), a));
  }
}

TEST(Cost, WorstOfTakesTheMinimumClearanceAndTheMaximumDeviation) {
  // Eq. 6 read as the componentwise worst: the deviation is minimised, so its worst is max.
  const Cost c = worstOf(Cost::of(0.3, 0.2), Cost::of(0.1, 0.9));
  EXPECT_DOUBLE_EQ(c.clearance.layer1, 0.1);
  EXPECT_DOUBLE_EQ(c.awareness.layer1, 0.9);
}

// Eq. 7: Cost(q) = Cost(Parent(q)) (+) Cost_Parent(q)(q) along a path, so a vertex's cost is
// the worst of its segments and never improves from the root outwards (Condition 2).
TEST(Cost, Equation7AlongAPath) {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const auto segments = randomCosts(rng, 1 + trial % 12);
    Cost path = Cost::identity();
    Cost worst_so_far = Cost::identity();
    for (const Cost& s : segments) {
      const Cost previous = path;
      path = extend(path, s);
      worst_so_far = worstOf(worst_so_far, s);
      EXPECT_TRUE(sameLayer1(path, worst_so_far));
      if (!previous.empty()) {
        EXPECT_TRUE(noBetter(path, previous));
      }
    }
    EXPECT_EQ(path.segments, static_cast<int>(segments.size()));
  }
}

TEST(Cost, AlphaOneZeroOrdersByClearanceAlone) {
  CostWeights w;
  w.alpha_clearance = 1.0;
  w.alpha_awareness = 0.0;
  std::mt19937_64 rng(3);
  const auto costs = randomCosts(rng, 400);
  for (std::size_t i = 0; i + 1 < costs.size(); ++i) {
    const Cost& a = costs[i];
    const Cost& b = costs[i + 1];
    const double ca = std::max(a.clearance.layer1, w.clearance_floor), cb = std::max(b.clearance.layer1, w.clearance_floor);
    EXPECT_EQ(preferred(a, b, w), ca > cb) << ca << " " << cb;
  }
}

TEST(Cost, PreferenceFollowsEachObjective) {
  const CostWeights w;  // alpha = (0.7, 0.3)
  EXPECT_TRUE(preferred(Cost::of(0.3, 0.5), Cost::of(0.2, 0.5), w));   // more clearance
  EXPECT_TRUE(preferred(Cost::of(0.2, 0.4), Cost::of(0.2, 0.5), w));   // less deviation
  EXPECT_FALSE(preferred(Cost::of(0.2, 0.5), Cost::of(0.2, 0.5), w));  // equal: neither
  // Any valid cost beats Algorithm 3's WorstCost(); WorstCost beats nothing.
  std::mt19937_64 rng(4);
  for (const Cost& c : randomCosts(rng, 100)) {
    if (c.clearance.layer1 > w.clearance_floor) {
      EXPECT_TRUE(preferred(c, Cost::worst(), w));
    }
    EXPECT_FALSE(preferred(Cost::worst(), c, w));
  }
}

TEST(Cost, FloorsKeepEquation2FiniteAtZeroCost) {
  const CostWeights w;
  const Cost fulfilled = Cost::of(0.2, 0.0);  // awareness fulfilled: deviation 0
  const Cost grazing = Cost::of(0.0, 0.3);    // touching
  const Cost no_obstacle = Cost::of(std::numeric_limits<double>::infinity(), 0.1);
  for (const Cost* a : {&fulfilled, &grazing, &no_obstacle}) {
    for (const Cost* b : {&fulfilled, &grazing, &no_obstacle}) {
      EXPECT_TRUE(std::isfinite(g(*a, *b, w)));
    }
  }
  EXPECT_TRUE(preferred(fulfilled, Cost::of(0.2, 0.01), w));
  EXPECT_FALSE(preferred(no_obstacle, Cost::of(std::numeric_limits<double>::infinity(), 0.1), w));
}

// The known cycle of Eq. 2: at alpha = (0.7, 0.3), a >_g b, b >_g c and c >_g a.
TEST(Cost, PreferenceIsNotTransitiveSoCostsAreSortedByAScalarKey) {
  const CostWeights w;
  const Cost a = Cost::of(0.4018, 1.2491), b = Cost::of(0.1676, 0.2838), c = Cost::of(0.4574, 1.6378);
  EXPECT_TRUE(preferred(a, b, w));
  EXPECT_TRUE(preferred(b, c, w));
  EXPECT_TRUE(preferred(c, a, w));

  // Sorting by scalarKey (against a fixed reference) is a strict weak ordering, even with
  // the cycle mixed into many other costs; the same input gives the same order.
  std::mt19937_64 rng(5);
  std::vector<Cost> costs = randomCosts(rng, 2000);
  for (int i = 0; i < 50; ++i) costs.insert(costs.end(), {a, b, c});
  const Cost reference = Cost::of(0.2, 0.5);
  auto by_key = [&](const Cost& x, const Cost& y) { return scalarKey(x, reference, w) > scalarKey(y, reference, w); };
  std::vector<Cost> sorted = costs;
  std::sort(sorted.begin(), sorted.end(), by_key);
  for (std::size_t i = 0; i + 1 < sorted.size(); ++i) {
    EXPECT_GE(scalarKey(sorted[i], reference, w), scalarKey(sorted[i + 1], reference, w));
  }
  std::vector<Cost> again = costs;
  std::sort(again.begin(), again.end(), by_key);
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_TRUE(sameLayer1(sorted[i], again[i]));

  // The key grows with the clearance and falls with the deviation.
  EXPECT_GT(scalarKey(Cost::of(0.3, 0.5), reference, w), scalarKey(Cost::of(0.2, 0.5), reference, w));
  EXPECT_GT(scalarKey(Cost::of(0.2, 0.4), reference, w), scalarKey(Cost::of(0.2, 0.5), reference, w));
}

// Fig. 8: two paths share their worst (first) segment, so layer 1 cannot choose; layer 2
// holds the value reached while escaping (c14 for P*, c23 for P^) and decides.
TEST(Cost, LayerTwoBreaksLayerOneTiesAsInFigure8) {
  const CostWeights w;
  Cost p_star = Cost::identity(), p_hat = Cost::identity();
  for (double c : {0.10, 0.20, 0.30, 0.40}) p_star = extend(p_star, Cost::of(c, 0.5));
  for (double c : {0.10, 0.15, 0.30}) p_hat = extend(p_hat, Cost::of(c, 0.5));
  EXPECT_DOUBLE_EQ(p_star.clearance.layer1, p_hat.clearance.layer1);
  EXPECT_DOUBLE_EQ(p_star.clearance.layer2, 0.40);
  EXPECT_DOUBLE_EQ(p_hat.clearance.layer2, 0.30);
  EXPECT_TRUE(preferred(p_star, p_hat, w));
  EXPECT_FALSE(preferred(p_hat, p_star, w));
}

TEST(Cost, LayerTwoTurnsBackToTheWorstOnceTheObjectiveWorsens) {
  Cost path = Cost::identity();
  for (double c : {0.10, 0.30, 0.50, 0.40, 0.45}) path = extend(path, Cost::of(c, 0.0));
  EXPECT_DOUBLE_EQ(path.clearance.layer1, 0.10);
  EXPECT_DOUBLE_EQ(path.clearance.layer2, 0.40);  // worst after the escape
  EXPECT_FALSE(path.clearance.escaping);

  // The deviation is minimised: escaping means decreasing.
  Cost gaze = Cost::identity();
  for (double d : {1.0, 0.8, 0.5, 0.7, 0.6}) gaze = extend(gaze, Cost::of(0.2, d));
  EXPECT_DOUBLE_EQ(gaze.awareness.layer1, 1.0);
  EXPECT_DOUBLE_EQ(gaze.awareness.layer2, 0.7);
}

TEST(Cost, LayerOneDecidesWhenItDiffers) {
  const CostWeights w;
  Cost good_start = Cost::identity(), bad_start = Cost::identity();
  for (double c : {0.2, 0.2}) good_start = extend(good_start, Cost::of(c, 0.5));
  for (double c : {0.1, 0.5, 0.6}) bad_start = extend(bad_start, Cost::of(c, 0.5));
  EXPECT_TRUE(preferred(good_start, bad_start, w));  // 0.2 > 0.1 at layer 1, whatever layer 2 says
}

}  // namespace
}  // namespace safeplan
