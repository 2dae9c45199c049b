// sinCos() (the forward kinematics' sines and cosines) against libm.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "safeplan/model/sin_cos.hpp"

namespace safeplan {
namespace {

// Every angle a joint can take and far beyond, the quadrant boundaries (where the reduction
// and the quadrant choice change) and their neighbours, zero of both signs: within 4.5e-16 of
// libm's values (which are within half a unit in the last place). Fails with a coefficient of
// the series changed in its 5th digit, or with pi/2 in one part only at large angles.
TEST(SinCos, AgreesWithLibmEverywhereAJointGoes) {
  std::mt19937_64 rng(15);
  std::vector<double> x;
  std::uniform_real_distribution<double> joint(-7.0, 7.0), far(-1e5, 1e5);
  for (int i = 0; i < 200000; ++i) x.push_back(joint(rng));
  for (int i = 0; i < 20000; ++i) x.push_back(far(rng));
  for (int k = -80; k <= 80; ++k) {
    const double b = k * (M_PI / 4.0);
    x.push_back(b);
    x.push_back(std::nextafter(b, 1e9));
    x.push_back(std::nextafter(b, -1e9));
  }
  x.push_back(0.0);
  x.push_back(-0.0);
  x.push_back(1e-300);
  std::vector<double> s(x.size()), c(x.size());
  sinCos(x.data(), x.size(), s.data(), c.data());
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    worst = std::max({worst, std::abs(s[i] - std::sin(x[i])), std::abs(c[i] - std::cos(x[i]))});
    ASSERT_LE(std::abs(s[i] - std::sin(x[i])), 4.5e-16) << "sin(" << x[i] << ")";
    ASSERT_LE(std::abs(c[i] - std::cos(x[i])), 4.5e-16) << "cos(" << x[i] << ")";
  }
  EXPECT_EQ(s[x.size() - 3], 0.0);
  EXPECT_EQ(c[x.size() - 3], 1.0);
  std::printf("worst difference from libm: %.3g\n", worst);
}

// Outside the reduction's range, and for infinities and NaN, libm's own answers.
TEST(SinCos, BeyondItsRangeLibmAnswers) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> x = {2e5, -3e7, 1e300, inf, -inf, std::numeric_limits<double>::quiet_NaN()};
  std::vector<double> s(x.size()), c(x.size());
  sinCos(x.data(), x.size(), s.data(), c.data());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(s[i], std::sin(x[i])) << x[i];
    EXPECT_EQ(c[i], std::cos(x[i])) << x[i];
  }
  for (std::size_t i = 3; i < x.size(); ++i) {
    EXPECT_TRUE(std::isnan(s[i]) && std::isnan(c[i])) << x[i];
  }
}

}  // namespace
}  // namespace safeplan
