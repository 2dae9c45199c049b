#include "safeplan/model/sin_cos.hpp"

#include <cmath>
#include <cstdint>

namespace safeplan {
namespace {

// x = k pi/2 + r with k the nearest integer to x 2/pi and |r| <= pi/4 (Cody and Waite's
// reduction): pi/2 in two parts, the first with 33 significant bits, so that k * kPio2Hi is
// exact for |k| < 2^20 and x - k * kPio2Hi is exact too (the two are within a factor 2 of each
// other, Sterbenz). The part of pi/2 beyond the two, 2e-21, adds at most k * 2e-21 to r.
constexpr double kTwoOverPi = 0.636619772367581343076;
constexpr double kPio2Hi = 1.57079632673412561417e+00;
constexpr double kPio2Lo = 6.07710050650619224932e-11;
// Adding and subtracting 1.5 * 2^52 rounds a double of magnitude below 2^51 to the nearest
// integer (in the default rounding mode), without a call.
constexpr double kRoundingShift = 6755399441055744.0;

// Taylor series on |r| <= pi/4: the first terms left out, r^19 / 19! and r^20 / 20!, are below
// 1e-19, far under the rounding of the sums.
constexpr double kS[] = {-1.0 / 6.0,
                         1.0 / 120.0,
                         -1.0 / 5040.0,
                         1.0 / 362880.0,
                         -1.0 / 39916800.0,
                         1.0 / 6227020800.0,
                         -1.0 / 1307674368000.0,
                         1.0 / 355687428096000.0};  // r^3 .. r^17
constexpr double kC[] = {-1.0 / 2.0,
                         1.0 / 24.0,
                         -1.0 / 720.0,
                         1.0 / 40320.0,
                         -1.0 / 3628800.0,
                         1.0 / 479001600.0,
                         -1.0 / 87178291200.0,
                         1.0 / 20922789888000.0,
                         -1.0 / 6402373705728000.0};  // r^2 .. r^18

}  // namespace

void sinCos(const double* x, std::size_t n, double* s, double* c) {
  for (std::size_t i = 0; i < n; ++i) {
    const double v = x[i];
    // k = 0 outside the range (inf and NaN included), so that its conversion below is defined.
    const double k = std::abs(v) <= kSinCosRange ? (v * kTwoOverPi + kRoundingShift) - kRoundingShift : 0.0;
    const double r = (v - k * kPio2Hi) - k * kPio2Lo;
    const double z = r * r;
    const double ps =
        kS[0] + z * (kS[1] + z * (kS[2] + z * (kS[3] + z * (kS[4] + z * (kS[5] + z * (kS[6] + z * kS[7]))))));
    const double pc =
        kC[1] + z * (kC[2] + z * (kC[3] + z * (kC[4] + z * (kC[5] + z * (kC[6] + z * (kC[7] + z * kC[8]))))));
    const double sin_r = r + r * z * ps;
    const double cos_r = 1.0 + z * (kC[0] + z * pc);
    // sin(r + q pi/2) and cos(r + q pi/2) for the quadrant q = k mod 4 (two's complement:
    // -1 & 3 = 3).
    const auto q = static_cast<std::int32_t>(k);
    const bool odd = (q & 1) != 0;
    const double a = odd ? cos_r : sin_r, b = odd ? sin_r : cos_r;
    s[i] = (q & 2) != 0 ? -a : a;
    c[i] = ((q + 1) & 2) != 0 ? -b : b;
  }
  // Beyond the reduction's range (and for inf and NaN, whose k is meaningless): libm.
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::abs(x[i]) <= kSinCosRange)) {
      s[i] = std::sin(x[i]);
      c[i] = std::cos(x[i]);
    }
  }
}

}  // namespace safeplan
