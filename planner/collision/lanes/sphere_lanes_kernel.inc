// The body of the obstacle-lane sphere loop (sphere_lanes.hpp), included by each kernel
// translation unit (sphere_lanes_portable.cpp, sphere_lanes_avx512.cpp), which builds it for
// its own instruction set: 8-float vectors (simd::F8), and 16-float ones (simd::F16) where
// the file is built for AVX-512 (SAFEPLAN_SIMD_F16). The vector operations are simd.hpp's,
// the per-shape formulas sphere_distance.hpp's, as for the double-precision loop.
// Everything here has internal linkage (see sphere_lanes.hpp for why that matters).
// No allocation, no call and no virtual dispatch inside the loops: one template per shape.
#include "safeplan/collision/simd.hpp"
#include "safeplan/collision/sphere_distance.hpp"

namespace {

using safeplan::simd::F8;
using safeplan::simd::load;
using safeplan::simd::splat;
using safeplan::simd::store;
using safeplan::simd::vmin;
#if SAFEPLAN_SIMD_F16
using safeplan::simd::F16;
#endif

// The shapes as the lanes evaluate them: a centre inside a box or a cylinder counts as
// distance 0 (sphere_lanes.hpp: those pairs are contacts, which the engine redoes in double
// precision), which saves the inside terms in the innermost loop.
namespace sd = safeplan::sphere_distance;
using BoxLane = sd::Box<sd::Inside::Zero>;
using SphereLane = sd::Sphere<sd::Inside::Zero>;
using CylinderLane = sd::Cylinder<sd::Inside::Zero>;
using CapsuleLane = sd::Capsule<sd::Inside::Zero>;

// The obstacles of one block of lanes, loaded once per block.
template <class V>
struct BlockObstacles {
  V m[9], b[3], p[3];
};

// Link frame straight into the obstacle frame: A = m R and e = m p + b, so that a sphere
// centre c of the link frame is at A c + e (ae[0..8] = A row-major, ae[9..11] = e). Nine
// multiply-adds per sphere instead of eighteen.
template <class V>
inline void linkToObstacle(const BlockObstacles<V>& o, const safeplan::lanes::SlotPose& pose, V* ae) {
  const float* r = pose.r;
  const float* t = pose.p;
  for (int i = 0; i < 3; ++i) {
    const V mi0 = o.m[3 * i], mi1 = o.m[3 * i + 1], mi2 = o.m[3 * i + 2];
    for (int j = 0; j < 3; ++j) ae[3 * i + j] = mi0 * r[j] + mi1 * r[3 + j] + mi2 * r[6 + j];
    ae[9 + i] = o.b[i] + mi0 * t[0] + mi1 * t[1] + mi2 * t[2];
  }
}

template <class V>
struct Centres {
  V x, y, z;
};

// The smallest (centre distance - radius) over the runs [run_first, run_last) of one slot,
// `step` spheres at a time from run_begin; centre(i) gives the centres of spheres i.. as
// lanes (one sphere broadcast, or S spheres per obstacle).
template <class V, class Shape, class Centre>
inline V slotMinimum(const V* ae, const BlockObstacles<V>& o, const std::uint32_t* run_begin, const float* run_radius,
                     std::uint32_t run_first, std::uint32_t run_last, std::uint32_t step, Centre centre) {
  const V a00 = ae[0], a01 = ae[1], a02 = ae[2], a10 = ae[3], a11 = ae[4], a12 = ae[5], a20 = ae[6], a21 = ae[7],
          a22 = ae[8], e0 = ae[9], e1 = ae[10], e2 = ae[11];
  const V p0 = o.p[0], p1 = o.p[1], p2 = o.p[2];
  V best = splat<V>(3.0e38f);
  for (std::uint32_t run = run_first; run < run_last; ++run) {
    V key = splat<V>(3.0e38f);
    for (std::uint32_t i = run_begin[run]; i < run_begin[run + 1]; i += step) {
      const Centres<V> c = centre(i);
      // e first: three fused multiply-adds per coordinate.
      const V lx = e0 + a00 * c.x + a01 * c.y + a02 * c.z;
      const V ly = e1 + a10 * c.x + a11 * c.y + a12 * c.z;
      const V lz = e2 + a20 * c.x + a21 * c.y + a22 * c.z;
      key = vmin(key, Shape::key(lx, ly, lz, p0, p1, p2));
    }
    best = vmin(best, Shape::distance(key, p0, p1, p2) - run_radius[run]);
  }
  return best;
}

// Slots per pass of laneBlock(): their transforms are computed first and kept on the stack
// (12 vectors each), so that the sphere loop holds only one slot's in registers.
constexpr std::size_t kSlotChunk = 16;

// One block of lanes [lane, lane + width of V), one obstacle per lane, against every slot.
template <class V, class Shape>
inline void laneBlock(const safeplan::lanes::SphereRuns& sp, const safeplan::lanes::ObstacleLanes& ob, std::size_t lane,
                      const safeplan::lanes::SlotPose* poses, float* out) {
  BlockObstacles<V> o;
  for (int i = 0; i < 9; ++i) o.m[i] = load<V>(ob.m[i] + lane);
  for (int i = 0; i < 3; ++i) o.b[i] = load<V>(ob.b[i] + lane), o.p[i] = load<V>(ob.p[i] + lane);
  const auto broadcast = [&sp](std::uint32_t i) { return Centres<V>{splat<V>(sp.x[i]), splat<V>(sp.y[i]), splat<V>(sp.z[i])}; };
  V ae[kSlotChunk][12];
  for (std::size_t first = 0; first < sp.slots; first += kSlotChunk) {
    const std::size_t last = first + kSlotChunk < sp.slots ? first + kSlotChunk : sp.slots;
    for (std::size_t s = first; s < last; ++s) linkToObstacle(o, poses[s], ae[s - first]);
    for (std::size_t s = first; s < last; ++s) {
      const V best = slotMinimum<V, Shape>(ae[s - first], o, sp.run_begin, sp.run_radius, sp.slot_run_begin[s],
                                           sp.slot_run_begin[s + 1], 1, broadcast);
      store<V>(out + s * ob.lanes + lane, best);
    }
  }
}

#if SAFEPLAN_SIMD_F16
// A remainder of K <= 8 obstacles still costs a whole vector per sphere in laneBlock(). Here
// one 16-lane vector holds K obstacles x S = 16 / K consecutive spheres instead: lane j is
// obstacle j / S against sphere i + j % S. The runs are padded to a multiple of 4 spheres by
// repeating their last one (SphereRuns::x4), which leaves each minimum unchanged.
using I16 = int __attribute__((vector_size(64)));

template <int S>
inline F16 phaseLoad(const float* p);  // lanes j -> p[j % S]
template <>
inline F16 phaseLoad<4>(const float* p) { return _mm512_broadcast_f32x4(_mm_loadu_ps(p)); }
template <>
inline F16 phaseLoad<2>(const float* p) {
  double two;
  __builtin_memcpy(&two, p, sizeof two);
  return _mm512_castpd_ps(_mm512_set1_pd(two));
}

template <int S>
inline F16 spreadObstacles(const float* p) {  // lanes j -> p[j / S], p[0 .. 16 / S) read
  static_assert(S == 2 || S == 4);
  const I16 index = S == 4 ? I16{0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3}
                           : I16{0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7};
  const __m512 loaded = S == 4 ? _mm512_zextps128_ps512(_mm_loadu_ps(p)) : _mm512_zextps256_ps512(_mm256_loadu_ps(p));
  return _mm512_permutexvar_ps(reinterpret_cast<const __m512i&>(index), loaded);
}

template <int S>
inline F16 minOverPhases(F16 v) {  // every lane: the minimum over its obstacle's S lanes
  // One permutation instruction each (GCC's __builtin_shuffle, which clang lacks, compiled
  // to the same one).
  const I16 swap1 = {1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14};
  v = vmin(v, _mm512_permutexvar_ps(reinterpret_cast<const __m512i&>(swap1), v));
  if constexpr (S == 4) {
    const I16 swap2 = {2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13};
    v = vmin(v, _mm512_permutexvar_ps(reinterpret_cast<const __m512i&>(swap2), v));
  }
  return v;
}

template <int S, class Shape>
inline void packedBlock(const safeplan::lanes::SphereRuns& sp, const safeplan::lanes::ObstacleLanes& ob, std::size_t lane,
                        const safeplan::lanes::SlotPose* poses, float* out) {
  constexpr int K = 16 / S;
  BlockObstacles<F16> o;
  for (int i = 0; i < 9; ++i) o.m[i] = spreadObstacles<S>(ob.m[i] + lane);
  for (int i = 0; i < 3; ++i) o.b[i] = spreadObstacles<S>(ob.b[i] + lane), o.p[i] = spreadObstacles<S>(ob.p[i] + lane);
  const auto phases = [&sp](std::uint32_t i) {
    return Centres<F16>{phaseLoad<S>(sp.x4 + i), phaseLoad<S>(sp.y4 + i), phaseLoad<S>(sp.z4 + i)};
  };
  for (std::size_t s = 0; s < sp.slots; ++s) {
    F16 ae[12];
    linkToObstacle(o, poses[s], ae);
    const F16 best = slotMinimum<F16, Shape>(ae, o, sp.run_begin4, sp.run_radius, sp.slot_run_begin[s],
                                             sp.slot_run_begin[s + 1], S, phases);
    const F16 folded = minOverPhases<S>(best);
    float* row = out + s * ob.lanes + lane;
    for (int k = 0; k < K; ++k) row[k] = folded[k * S];
  }
}
#endif

template <class Shape>
inline void segmentLanes(const safeplan::lanes::SphereRuns& sp, const safeplan::lanes::ObstacleLanes& ob,
                         const safeplan::lanes::LaneSegment& seg, const safeplan::lanes::SlotPose* poses, float* out) {
  std::size_t lane = seg.begin;
  const std::size_t used_end = seg.begin + seg.used;
#if SAFEPLAN_SIMD_F16
  for (; lane + 16 <= used_end || (lane + 8 < used_end); lane += 16) laneBlock<F16, Shape>(sp, ob, lane, poses, out);
  if (lane + 4 < used_end) {
    packedBlock<2, Shape>(sp, ob, lane, poses, out);  // 5 to 8 obstacles left
  } else if (lane < used_end) {
    packedBlock<4, Shape>(sp, ob, lane, poses, out);  // 1 to 4 obstacles left
  }
#else
  for (; lane < used_end; lane += 8) laneBlock<F8, Shape>(sp, ob, lane, poses, out);
#endif
}

inline void allLanes(const safeplan::lanes::SphereRuns& sp, const safeplan::lanes::ObstacleLanes& ob,
                     const safeplan::lanes::SlotPose* poses, float* out) {
  using safeplan::lanes::LaneShape;
  for (std::size_t k = 0; k < ob.segment_count; ++k) {
    const auto& seg = ob.segments[k];
    switch (seg.shape) {
      case LaneShape::Box: segmentLanes<BoxLane>(sp, ob, seg, poses, out); break;
      case LaneShape::Sphere: segmentLanes<SphereLane>(sp, ob, seg, poses, out); break;
      case LaneShape::Cylinder: segmentLanes<CylinderLane>(sp, ob, seg, poses, out); break;
      case LaneShape::Capsule: segmentLanes<CapsuleLane>(sp, ob, seg, poses, out); break;
    }
  }
}

}  // namespace
