// The obstacle-lane sphere loop (sphere_lanes.hpp) for the project's own compile flags:
// 8 floats per vector (simd.hpp), one AVX register where the build enables AVX, two SSE
// halves otherwise.
#include "sphere_lanes.hpp"

#include "sphere_lanes_kernel.inc"

namespace safeplan::lanes {

void portableKernel(const SphereRuns& spheres, const ObstacleLanes& obstacles, const SlotPose* poses, float* out) {
  allLanes(spheres, obstacles, poses, out);
}

}  // namespace safeplan::lanes
