// The 8-float vector of the obstacle-lane loop and its operations, for the two kernel
// translation units (sphere_lanes_portable.cpp, sphere_lanes_avx512.cpp). Everything here
// has internal linkage, so each file gets its own copy built for its own instruction set.
// With AVX (both files on AVX machines) each operation is one instruction; without it
// (SAFEPLAN_NATIVE=OFF, portable file) GCC splits the vectors into SSE halves.
#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace {
using V8 = float __attribute__((vector_size(32)));
template <class V>
inline V splat(float x);  // every lane set to x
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
}  // namespace
