#pragma once
// The sines and cosines of a configuration's joint angles, all at once, for the forward
// kinematics (GroupKinematics::setConfiguration()). libm's sincos() took a tenth of a planner
// segment's cost (Eq. 4, bench_planner, perf) for 7 angles per state; one loop over the angles
// with no call and no branch per angle lets the compiler keep them in vector lanes.
#include <cstddef>

namespace safeplan {

/// s[i] = sin(x[i]) and c[i] = cos(x[i]) [x in rad] for i < n, within 4.5e-16 of the exact
/// values (2 units in the last place at 1) for |x| <= kSinCosRange; outside that range, and
/// for infinities and NaN, std::sin() and std::cos() answer. x may not alias s or c.
void sinCos(const double* x, std::size_t n, double* s, double* c);

/// [rad] Where sinCos()'s own reduction holds its accuracy (every joint angle is far inside).
inline constexpr double kSinCosRange = 1e5;

}  // namespace safeplan
