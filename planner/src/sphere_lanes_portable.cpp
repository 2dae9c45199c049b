// The obstacle-lane sphere loop (sphere_lanes.hpp) for the project's own compile flags:
// 8 floats per vector, one AVX register where the build enables AVX, two SSE halves
// otherwise.
#include "sphere_lanes.hpp"

#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace {
using V8 = float __attribute__((vector_size(32)));
template <class V>
inline V splat(float x);
#if defined(__AVX__)
template <>
inline V8 splat<V8>(float x) { return _mm256_set1_ps(x); }
inline V8 vmin(V8 a, V8 b) { return _mm256_min_ps(a, b); }
inline V8 vmax(V8 a, V8 b) { return _mm256_max_ps(a, b); }
inline V8 vabs(V8 a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a); }
inline V8 vsqrt(V8 a) { return _mm256_sqrt_ps(a); }
#else
template <>
inline V8 splat<V8>(float x) { return V8{x, x, x, x, x, x, x, x}; }
inline V8 vmin(V8 a, V8 b) { return a < b ? a : b; }
inline V8 vmax(V8 a, V8 b) { return a > b ? a : b; }
inline V8 vabs(V8 a) { return a < 0.0f ? -a : a; }
inline V8 vsqrt(V8 a) {
  V8 r;
  for (int l = 0; l < 8; ++l) r[l] = __builtin_sqrtf(a[l]);
  return r;
}
#endif
inline V8 vexcess(V8 x, V8 h) { return vmax(vabs(x) - h, V8{}); }
}  // namespace

#define SAFEPLAN_LANES_WIDE 0
#include "sphere_lanes_kernel.inc"

namespace safeplan::lanes {

void portableKernel(const SphereRuns& spheres, const ObstacleLanes& obstacles, const SlotPose* poses, float* out) {
  allLanes(spheres, obstacles, poses, out);
}

}  // namespace safeplan::lanes
