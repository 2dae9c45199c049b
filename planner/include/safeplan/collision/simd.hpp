#pragma once
// The one vector abstraction of the distance loops (paper §6.1): the scalar and vector types
// the per-shape formulas of sphere_distance.hpp are instantiated for, and the operations
// those formulas and the loops use, each as few instructions as the target allows.
//
//   double, float  the scalar bounds and the tests;
//   D4             4 doubles: 4 spheres of one group in the double-precision loop
//                  (distance_engine.cpp);
//   F8             8 floats: 8 obstacles in the single-precision lanes (collision/lanes/);
//   F16            16 floats, only where the translation unit is built for AVX-512
//                  (SAFEPLAN_SIMD_F16; lanes/sphere_lanes_avx512.cpp).
//
// Everything here has internal linkage (an unnamed namespace) and calls no library code:
// the AVX-512 translation unit includes this header too, and an inline function with
// external linkage compiled there could be the copy the linker keeps for a processor without
// AVX-512. Each translation unit thus gets its own copies, built for its own instruction set.
// The types are GCC/Clang vector extensions: element-wise operators, and ?: lane-wise.
#if defined(__AVX__)
#include <immintrin.h>
#endif

#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512DQ__)
#define SAFEPLAN_SIMD_F16 1
#else
#define SAFEPLAN_SIMD_F16 0
#endif

// Without AVX (SAFEPLAN_NATIVE=OFF) GCC notes that 32-byte vector arguments would have
// another ABI; every function here is internal and inlined, so no caller can see one.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace safeplan::simd {
namespace {

using D4 = double __attribute__((vector_size(32)));
using F8 = float __attribute__((vector_size(32)));
#if SAFEPLAN_SIMD_F16
using F16 = float __attribute__((vector_size(64)));
#endif

/// The element type of V (V itself for a scalar).
template <class V>
struct Lane {
  using type = V;
};
template <>
struct Lane<D4> {
  using type = double;
};
template <>
struct Lane<F8> {
  using type = float;
};
#if SAFEPLAN_SIMD_F16
template <>
struct Lane<F16> {
  using type = float;
};
#endif
template <class V>
using lane_t = typename Lane<V>::type;

/// Every lane set to x.
template <class V>
inline V splat(lane_t<V> x) {
  return x;  // scalars
}

/// sizeof(V) bytes from p, which needs no alignment; and back.
template <class V>
inline V load(const lane_t<V>* p) {
  V v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <class V>
inline void store(lane_t<V>* p, V v) {
  __builtin_memcpy(p, &v, sizeof v);
}

/// a where the mask (a comparison of V) is set, b elsewhere.
template <class M, class V>
inline V vselect(M mask, V a, V b) {
  return mask ? a : b;
}

// ---- scalars ----
inline double vmin(double a, double b) { return a < b ? a : b; }
inline double vmax(double a, double b) { return a > b ? a : b; }
inline double vabs(double a) { return __builtin_fabs(a); }
inline double vsqrt(double a) { return __builtin_sqrt(a); }
inline float vmin(float a, float b) { return a < b ? a : b; }
inline float vmax(float a, float b) { return a > b ? a : b; }
inline float vabs(float a) { return __builtin_fabsf(a); }
inline float vsqrt(float a) { return __builtin_sqrtf(a); }

// ---- D4 and F8 ----
#if defined(__AVX__)
// Single instructions (the portable forms below compile to a compare and a blend each,
// because of their NaN and signed-zero semantics).
template <>
inline D4 splat<D4>(double x) { return _mm256_set1_pd(x); }
template <>
inline F8 splat<F8>(float x) { return _mm256_set1_ps(x); }
inline D4 vmin(D4 a, D4 b) { return _mm256_min_pd(a, b); }
inline D4 vmax(D4 a, D4 b) { return _mm256_max_pd(a, b); }
inline D4 vabs(D4 a) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a); }
inline D4 vsqrt(D4 a) { return _mm256_sqrt_pd(a); }
inline F8 vmin(F8 a, F8 b) { return _mm256_min_ps(a, b); }
inline F8 vmax(F8 a, F8 b) { return _mm256_max_ps(a, b); }
inline F8 vabs(F8 a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a); }
inline F8 vsqrt(F8 a) { return _mm256_sqrt_ps(a); }
#else
// Two SSE halves each.
template <>
inline D4 splat<D4>(double x) { return D4{x, x, x, x}; }
template <>
inline F8 splat<F8>(float x) { return F8{x, x, x, x, x, x, x, x}; }
inline D4 vmin(D4 a, D4 b) { return a < b ? a : b; }
inline D4 vmax(D4 a, D4 b) { return a > b ? a : b; }
inline D4 vabs(D4 a) { return a < 0.0 ? -a : a; }
inline D4 vsqrt(D4 a) {
  D4 r;
  for (int l = 0; l < 4; ++l) r[l] = __builtin_sqrt(a[l]);
  return r;
}
inline F8 vmin(F8 a, F8 b) { return a < b ? a : b; }
inline F8 vmax(F8 a, F8 b) { return a > b ? a : b; }
inline F8 vabs(F8 a) { return a < 0.0f ? -a : a; }
inline F8 vsqrt(F8 a) {
  F8 r;
  for (int l = 0; l < 8; ++l) r[l] = __builtin_sqrtf(a[l]);
  return r;
}
#endif

/// Bit l set where a[l] <= b[l] (false for NaN): which of four lanes pass a test, for loops
/// that go on with those lanes only.
#if defined(__AVX__)
inline unsigned lessEqualMask(D4 a, D4 b) {
  return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_LE_OQ)));
}
#else
inline unsigned lessEqualMask(D4 a, D4 b) {
  unsigned m = 0;
  for (int l = 0; l < 4; ++l) m |= a[l] <= b[l] ? 1u << l : 0u;
  return m;
}
#endif

// ---- F16 ----
#if SAFEPLAN_SIMD_F16
template <>
inline F16 splat<F16>(float x) { return _mm512_set1_ps(x); }
inline F16 vmin(F16 a, F16 b) { return _mm512_min_ps(a, b); }
inline F16 vmax(F16 a, F16 b) { return _mm512_max_ps(a, b); }
inline F16 vabs(F16 a) { return _mm512_abs_ps(a); }
inline F16 vsqrt(F16 a) { return _mm512_sqrt_ps(a); }
#endif

/// The excess max(|x| - h, 0) of a coordinate over a half extent h >= 0: the outside part
/// of a box's or a cylinder cap's distance.
template <class V>
inline V vexcess(V x, V h) {
  return vmax(vabs(x) - h, V{});
}
#if SAFEPLAN_SIMD_F16
// max(|x| - h, 0) as max(|x|, h) - h, which is the same number for h >= 0: VRANGEPS with
// imm 0b1011 (larger magnitude, sign cleared) does the first part in one instruction.
template <>
inline F8 vexcess<F8>(F8 x, F8 h) { return _mm256_range_ps(x, h, 0b1011) - h; }
template <>
inline F16 vexcess<F16>(F16 x, F16 h) { return _mm512_range_ps(x, h, 0b1011) - h; }
#endif

}  // namespace
}  // namespace safeplan::simd

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
