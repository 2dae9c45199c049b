// The body of the obstacle-lane sphere loop (sphere_lanes.hpp), included by each kernel
// translation unit after it has defined, in an unnamed namespace:
//   - vector types V8 (8 floats) and, optionally, V16 (16 floats), GCC vector extensions;
//   - vmin, vmax, vabs, vsqrt for each of them, single instructions where the target has them;
//   - SAFEPLAN_LANES_WIDE: 1 when V16 is available.
// Everything here has internal linkage (see sphere_lanes.hpp for why that matters).
// No allocation, no call and no virtual dispatch inside the loops: one template per shape.

namespace {

template <class V>
inline V loadLanes(const float* p) {
  V v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}

// Each shape: key(x, y, z) of a centre at (x, y, z) in the obstacle frame, monotone in the
// centre's distance to the obstacle (so the minimum key over a run of one radius marks its
// closest sphere), and distance(key) turning the run's minimum key into that distance.
struct BoxLane {
  template <class V>
  static V key(V x, V y, V z, V a, V b, V c) {
    const V zero = {};
    const V ox = vmax(vabs(x) - a, zero), oy = vmax(vabs(y) - b, zero), oz = vmax(vabs(z) - c, zero);
    return ox * ox + oy * oy + oz * oz;  // squared outside distance; 0 inside
  }
  template <class V>
  static V distance(V key, V, V, V) { return vsqrt(key); }
};

struct SphereLane {
  template <class V>
  static V key(V x, V y, V z, V, V, V) { return x * x + y * y + z * z; }
  template <class V>
  static V distance(V key, V radius, V, V) { return vsqrt(key) - radius; }  // signed
};

struct CapsuleLane {
  template <class V>
  static V key(V x, V y, V z, V, V half_length, V) {
    const V dz = z - vmax(vmin(z, half_length), -half_length);
    return x * x + y * y + dz * dz;
  }
  template <class V>
  static V distance(V key, V radius, V, V) { return vsqrt(key) - radius; }  // signed
};

struct CylinderLane {
  template <class V>
  static V key(V x, V y, V z, V radius, V half_length, V) {
    const V zero = {};
    const V orr = vmax(vsqrt(x * x + y * y) - radius, zero);
    const V oz = vmax(vabs(z) - half_length, zero);
    return orr * orr + oz * oz;  // squared outside distance; 0 inside
  }
  template <class V>
  static V distance(V key, V, V, V) { return vsqrt(key); }
};

// Slots per pass of laneBlock(): their transforms are computed first and kept on the stack
// (12 vectors each), so that the sphere loop holds only one slot's in registers.
constexpr std::size_t kSlotChunk = 16;

// One block of lanes [lane, lane + width of V) against every slot.
template <class V, class Shape>
inline void laneBlock(const safeplan::lanes::SphereRuns& sp, const safeplan::lanes::ObstacleLanes& ob, std::size_t lane,
                      const safeplan::lanes::SlotPose* poses, float* out) {
  V ae[kSlotChunk][12];
  for (std::size_t first = 0; first < sp.slots; first += kSlotChunk) {
    const std::size_t last = first + kSlotChunk < sp.slots ? first + kSlotChunk : sp.slots;
    {
      // Link frame straight into the obstacle frame: A = m R, e = m p + b, so that a centre
      // c of the link frame is at A c + e. Nine multiply-adds per sphere instead of eighteen.
      const V m0 = loadLanes<V>(ob.m[0] + lane), m1 = loadLanes<V>(ob.m[1] + lane), m2 = loadLanes<V>(ob.m[2] + lane);
      const V m3 = loadLanes<V>(ob.m[3] + lane), m4 = loadLanes<V>(ob.m[4] + lane), m5 = loadLanes<V>(ob.m[5] + lane);
      const V m6 = loadLanes<V>(ob.m[6] + lane), m7 = loadLanes<V>(ob.m[7] + lane), m8 = loadLanes<V>(ob.m[8] + lane);
      const V b0 = loadLanes<V>(ob.b[0] + lane), b1 = loadLanes<V>(ob.b[1] + lane), b2 = loadLanes<V>(ob.b[2] + lane);
      for (std::size_t s = first; s < last; ++s) {
        const float* r = poses[s].r;
        const float* t = poses[s].p;
        V* a = ae[s - first];
        a[0] = m0 * r[0] + m1 * r[3] + m2 * r[6];
        a[1] = m0 * r[1] + m1 * r[4] + m2 * r[7];
        a[2] = m0 * r[2] + m1 * r[5] + m2 * r[8];
        a[3] = m3 * r[0] + m4 * r[3] + m5 * r[6];
        a[4] = m3 * r[1] + m4 * r[4] + m5 * r[7];
        a[5] = m3 * r[2] + m4 * r[5] + m5 * r[8];
        a[6] = m6 * r[0] + m7 * r[3] + m8 * r[6];
        a[7] = m6 * r[1] + m7 * r[4] + m8 * r[7];
        a[8] = m6 * r[2] + m7 * r[5] + m8 * r[8];
        a[9] = m0 * t[0] + m1 * t[1] + m2 * t[2] + b0;
        a[10] = m3 * t[0] + m4 * t[1] + m5 * t[2] + b1;
        a[11] = m6 * t[0] + m7 * t[1] + m8 * t[2] + b2;
      }
    }
    const V p0 = loadLanes<V>(ob.p[0] + lane), p1 = loadLanes<V>(ob.p[1] + lane), p2 = loadLanes<V>(ob.p[2] + lane);
    for (std::size_t s = first; s < last; ++s) {
      const V* a = ae[s - first];
      const V a00 = a[0], a01 = a[1], a02 = a[2], a10 = a[3], a11 = a[4], a12 = a[5], a20 = a[6], a21 = a[7],
              a22 = a[8], e0 = a[9], e1 = a[10], e2 = a[11];
      V best = V{} + 3.0e38f;
      for (std::uint32_t run = sp.slot_run_begin[s]; run < sp.slot_run_begin[s + 1]; ++run) {
        V key = V{} + 3.0e38f;
        for (std::uint32_t i = sp.run_begin[run]; i < sp.run_begin[run + 1]; ++i) {
          const float x = sp.x[i], y = sp.y[i], z = sp.z[i];
          // e first: three fused multiply-adds per coordinate.
          const V lx = e0 + a00 * x + a01 * y + a02 * z;
          const V ly = e1 + a10 * x + a11 * y + a12 * z;
          const V lz = e2 + a20 * x + a21 * y + a22 * z;
          key = vmin(key, Shape::key(lx, ly, lz, p0, p1, p2));
        }
        best = vmin(best, Shape::distance(key, p0, p1, p2) - sp.run_radius[run]);
      }
      __builtin_memcpy(out + s * ob.lanes + lane, &best, sizeof best);
    }
  }
}

#if SAFEPLAN_LANES_WIDE
// A remainder of K <= 8 obstacles still costs a whole vector per sphere in laneBlock(). Here
// one 16-lane vector holds K obstacles x S = 16 / K consecutive spheres instead: lane j is
// obstacle j / S against sphere i + j % S. The runs are padded to a multiple of 4 spheres by
// repeating their last one (SphereRuns::x4), which leaves each minimum unchanged.
using I16 = int __attribute__((vector_size(64)));

template <int S>
inline V16 phaseLoad(const float* p);  // lanes j -> p[j % S]
template <>
inline V16 phaseLoad<4>(const float* p) { return _mm512_broadcast_f32x4(_mm_loadu_ps(p)); }
template <>
inline V16 phaseLoad<2>(const float* p) {
  double two;
  __builtin_memcpy(&two, p, sizeof two);
  return _mm512_castpd_ps(_mm512_set1_pd(two));
}

template <int S>
inline V16 spreadObstacles(const float* p) {  // lanes j -> p[j / S]
  V16 v;
  for (int j = 0; j < 16; ++j) v[j] = p[j / S];
  return v;
}

template <int S>
inline V16 minOverPhases(V16 v) {  // every lane: the minimum over its obstacle's S lanes
  const I16 swap1 = {1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14};
  v = vmin(v, __builtin_shuffle(v, swap1));
  if constexpr (S == 4) {
    const I16 swap2 = {2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13};
    v = vmin(v, __builtin_shuffle(v, swap2));
  }
  return v;
}

template <int S, class Shape>
inline void packedBlock(const safeplan::lanes::SphereRuns& sp, const safeplan::lanes::ObstacleLanes& ob, std::size_t lane,
                        const safeplan::lanes::SlotPose* poses, float* out) {
  using V = V16;
  constexpr int K = 16 / S;
  const V m0 = spreadObstacles<S>(ob.m[0] + lane), m1 = spreadObstacles<S>(ob.m[1] + lane), m2 = spreadObstacles<S>(ob.m[2] + lane);
  const V m3 = spreadObstacles<S>(ob.m[3] + lane), m4 = spreadObstacles<S>(ob.m[4] + lane), m5 = spreadObstacles<S>(ob.m[5] + lane);
  const V m6 = spreadObstacles<S>(ob.m[6] + lane), m7 = spreadObstacles<S>(ob.m[7] + lane), m8 = spreadObstacles<S>(ob.m[8] + lane);
  const V b0 = spreadObstacles<S>(ob.b[0] + lane), b1 = spreadObstacles<S>(ob.b[1] + lane), b2 = spreadObstacles<S>(ob.b[2] + lane);
  const V p0 = spreadObstacles<S>(ob.p[0] + lane), p1 = spreadObstacles<S>(ob.p[1] + lane), p2 = spreadObstacles<S>(ob.p[2] + lane);
  for (std::size_t s = 0; s < sp.slots; ++s) {
    const float* r = poses[s].r;
    const float* t = poses[s].p;
    const V a00 = m0 * r[0] + m1 * r[3] + m2 * r[6], a01 = m0 * r[1] + m1 * r[4] + m2 * r[7],
            a02 = m0 * r[2] + m1 * r[5] + m2 * r[8];
    const V a10 = m3 * r[0] + m4 * r[3] + m5 * r[6], a11 = m3 * r[1] + m4 * r[4] + m5 * r[7],
            a12 = m3 * r[2] + m4 * r[5] + m5 * r[8];
    const V a20 = m6 * r[0] + m7 * r[3] + m8 * r[6], a21 = m6 * r[1] + m7 * r[4] + m8 * r[7],
            a22 = m6 * r[2] + m7 * r[5] + m8 * r[8];
    const V e0 = m0 * t[0] + m1 * t[1] + m2 * t[2] + b0;
    const V e1 = m3 * t[0] + m4 * t[1] + m5 * t[2] + b1;
    const V e2 = m6 * t[0] + m7 * t[1] + m8 * t[2] + b2;
    V best = V{} + 3.0e38f;
    for (std::uint32_t run = sp.slot_run_begin[s]; run < sp.slot_run_begin[s + 1]; ++run) {
      V key = V{} + 3.0e38f;
      for (std::uint32_t i = sp.run_begin4[run]; i < sp.run_begin4[run + 1]; i += S) {
        const V x = phaseLoad<S>(sp.x4 + i), y = phaseLoad<S>(sp.y4 + i), z = phaseLoad<S>(sp.z4 + i);
        const V lx = e0 + a00 * x + a01 * y + a02 * z;
        const V ly = e1 + a10 * x + a11 * y + a12 * z;
        const V lz = e2 + a20 * x + a21 * y + a22 * z;
        key = vmin(key, Shape::key(lx, ly, lz, p0, p1, p2));
      }
      best = vmin(best, Shape::distance(key, p0, p1, p2) - sp.run_radius[run]);
    }
    const V folded = minOverPhases<S>(best);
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
#if SAFEPLAN_LANES_WIDE
  for (; lane + 16 <= used_end || (lane + 8 < used_end); lane += 16) laneBlock<V16, Shape>(sp, ob, lane, poses, out);
  if (lane + 4 < used_end) {
    packedBlock<2, Shape>(sp, ob, lane, poses, out);  // 5 to 8 obstacles left
  } else if (lane < used_end) {
    packedBlock<4, Shape>(sp, ob, lane, poses, out);  // 1 to 4 obstacles left
  }
#else
  for (; lane < used_end; lane += 8) laneBlock<V8, Shape>(sp, ob, lane, poses, out);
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
