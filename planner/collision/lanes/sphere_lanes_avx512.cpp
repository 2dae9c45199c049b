// The obstacle-lane sphere loop (sphere_lanes.hpp) built for AVX-512: 16 floats per
// register, 8 for a remainder. This file alone is compiled with -mavx512f -mavx512vl
// -mavx512dq (32 vector registers for 8 lanes too, VRANGEPS; see planner/CMakeLists.txt), so
// simd.hpp gives it simd::F16 and the one-instruction vexcess. It is only called after the
// processor has been asked whether it runs AVX-512, and it shares no inline code with the
// rest of the library: what it includes has internal linkage.
#include "sphere_lanes.hpp"

#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512DQ__)
// GCC 12 reports false -Wmaybe-uninitialized and -Wuninitialized inside its own AVX-512
// intrinsics (their pass-through operand is deliberately undefined); the whole file is
// this loop.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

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
