#pragma once
// The all-pairs sphere distance loop in single precision, with the obstacles in the SIMD
// lanes (paper §6.1, the Spheres model of distance_engine.hpp).
//
// Why a second loop beside the double-precision one of distance_engine.cpp: a query of
// every (link, obstacle) pair visits every sphere once per obstacle. Putting one obstacle
// in each lane and broadcasting the sphere centre gives the minimum over a link's spheres
// with no horizontal reduction and no padding of the spheres; single precision doubles the
// lanes per register. The rounding this costs is bounded (distance_engine.cpp derives the
// margin) and the engine subtracts the bound, so the result stays conservative.
//
// This header is shared by the engine and by the kernel translation units, one of which is
// compiled for AVX-512. It therefore declares only plain data (raw pointers, no inline
// library code), so that no inline function compiled for AVX-512 can be merged into code
// that runs on a processor without it.
#include <cstddef>
#include <cstdint>

namespace safeplan::lanes {

enum class LaneShape : std::uint8_t { Box, Sphere, Cylinder, Capsule };

/// Lanes are padded in units of this many (one AVX2 register of floats).
constexpr std::size_t kLaneBlock = 8;

/// A run of lanes that hold obstacles of one shape: [begin, end), end - begin a multiple
/// of kLaneBlock; the first `used` of them hold obstacles, the rest are padding.
struct LaneSegment {
  LaneShape shape;
  std::size_t begin, end, used;
};

/// Obstacles, one per lane, structure of arrays. For lane l:
///  - m[0..8][l]: the rotation taking root-frame vectors into the obstacle frame (row-major);
///  - b[0..2][l]: -m t, with t the obstacle origin in the root frame, so that the point
///    w (root frame) is m w + b in the obstacle frame;
///  - p[0..2][l]: box half extents; sphere radius; cylinder or capsule radius, half length.
/// Padding lanes sit 1e6 m away and are never read back.
struct ObstacleLanes {
  const float* m[9];
  const float* b[3];
  const float* p[3];
  std::size_t lanes;  ///< total, a multiple of kLaneBlock
  const LaneSegment* segments;
  std::size_t segment_count;
};

/// The spheres of every link slot in the link frame. Within a slot they come in runs of
/// one radius: run r is spheres [run_begin[r], run_begin[r + 1]) with radius run_radius[r];
/// slot s owns runs [slot_run_begin[s], slot_run_begin[s + 1]). x4, y4, z4 hold the same
/// runs each padded to a multiple of 4 spheres by repeating its last one: run r is
/// [run_begin4[r], run_begin4[r + 1]) there.
struct SphereRuns {
  const float* x;
  const float* y;
  const float* z;
  const std::uint32_t* run_begin;
  const float* x4;
  const float* y4;
  const float* z4;
  const std::uint32_t* run_begin4;
  const float* run_radius;
  const std::uint32_t* slot_run_begin;
  std::size_t slots;
};

/// root_T_link of one slot: rotation (row-major) and translation, root frame.
struct SlotPose {
  float r[9];
  float p[3];
};

/// out[s * lanes + l] = min over slot s's spheres of (the distance from the sphere centre
/// to obstacle l) - (the sphere radius), computed in single precision. For box and
/// cylinder obstacles the centre distance is the *outside* distance (0 for a centre inside
/// the obstacle), so a value <= 0 means "contact, depth unknown": the engine recomputes
/// those pairs in double precision. For sphere and capsule obstacles it is signed.
/// Preconditions: `poses` has spheres.slots entries; `out` has slots * lanes floats.
using Kernel = void (*)(const SphereRuns& spheres, const ObstacleLanes& obstacles, const SlotPose* poses,
                        float* out);

/// The loop built for the project's compile flags (AVX2 with SAFEPLAN_NATIVE on this kind
/// of machine, plain SSE otherwise).
void portableKernel(const SphereRuns& spheres, const ObstacleLanes& obstacles, const SlotPose* poses, float* out);

/// The same loop built for AVX-512 (16 lanes per register), or nullptr when the compiler
/// cannot build it or the processor (or the operating system) does not support it.
Kernel avx512Kernel();

}  // namespace safeplan::lanes
