// The obstacle-lane sphere loop (sphere_lanes.hpp) built for AVX-512: 16 floats per
// register, 8 for a remainder. This file alone is compiled with -mavx512f -mavx512vl
// -mavx512dq (32 vector registers for 8 lanes too, VRANGEPS; see planner/CMakeLists.txt). It
// is only called after the processor has been asked whether it runs AVX-512, and it shares
// no inline code with the rest of the library.
#include "sphere_lanes.hpp"

#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512DQ__)
#include <immintrin.h>

// GCC 12 reports false -Wmaybe-uninitialized and -Wuninitialized inside its own AVX-512
// intrinsics (their pass-through operand is deliberately undefined); the whole file is
// this loop.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

#include "sphere_lanes_v8.inc"

namespace {
using V16 = float __attribute__((vector_size(64)));
template <>
inline V16 splat<V16>(float x) { return _mm512_set1_ps(x); }
inline V16 vmin(V16 a, V16 b) { return _mm512_min_ps(a, b); }
inline V16 vmax(V16 a, V16 b) { return _mm512_max_ps(a, b); }
inline V16 vabs(V16 a) { return _mm512_abs_ps(a); }
inline V16 vsqrt(V16 a) { return _mm512_sqrt_ps(a); }
// max(|x| - h, 0) as max(|x|, h) - h, which is the same number for h >= 0: VRANGEPS with
// imm 0b1011 (larger magnitude, sign cleared) does the first part in one instruction.
inline V8 vexcess(V8 x, V8 h) { return _mm256_range_ps(x, h, 0b1011) - h; }
inline V16 vexcess(V16 x, V16 h) { return _mm512_range_ps(x, h, 0b1011) - h; }
}  // namespace

#define SAFEPLAN_LANES_WIDE 1
#include "sphere_lanes_kernel.inc"

namespace {
void avx512Lanes(const safeplan::lanes::SphereRuns& spheres, const safeplan::lanes::ObstacleLanes& obstacles,
                 const safeplan::lanes::SlotPose* poses, float* out) {
  allLanes(spheres, obstacles, poses, out);
}
}  // namespace

namespace safeplan::lanes {
Kernel avx512Kernel() {
  // libgcc's check covers both the processor's flag and the operating system's saving of
  // the AVX-512 registers.
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq")
             ? &avx512Lanes
             : nullptr;
}
}  // namespace safeplan::lanes

#else

namespace safeplan::lanes {
Kernel avx512Kernel() { return nullptr; }
}  // namespace safeplan::lanes

#endif
