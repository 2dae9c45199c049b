#include "safeplan/collision/distance_engine.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "fcl_shapes.hpp"
#include "safeplan/collision/motion_bound.hpp"
#include "safeplan/collision/simd.hpp"
#include "safeplan/collision/sphere_cover.hpp"
#include "safeplan/collision/sphere_distance.hpp"
#include "lanes/sphere_lanes.hpp"
#include "pair_table.hpp"
#include "sphere_tree.hpp"

namespace safeplan {

const char* distanceModelName(DistanceModel model) {
  return model == DistanceModel::Spheres ? "spheres" : "exact";
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// An obstacle as the hot loop wants it: the rotation that takes root-frame vectors into
// the obstacle frame (R^T, row-major), the obstacle origin, and the shape parameters.
struct ObstacleKernel {
  ShapeType type;
  double r[9];
  double t[3];
  double a, b, c;  // box: half extents; sphere: radius; cylinder/capsule: radius, half length
  // Convex: the polytope (owned by the obstacle's or the link's Shape, which outlive the
  // kernel), read in place by the convex loops below; null for the other shapes.
  const ConvexPolytope* polytope = nullptr;
};

ObstacleKernel makeKernel(const Obstacle& o) {
  ObstacleKernel k{};
  k.type = o.shape.type;
  const Eigen::Matrix3d rt = o.root_T_obstacle.linear().transpose();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) k.r[3 * i + j] = rt(i, j);
  for (int i = 0; i < 3; ++i) k.t[i] = o.root_T_obstacle.translation()[i];
  switch (o.shape.type) {
    case ShapeType::Box:
      k.a = 0.5 * o.shape.size.x(); k.b = 0.5 * o.shape.size.y(); k.c = 0.5 * o.shape.size.z();
      break;
    case ShapeType::Sphere: k.a = o.shape.radius; break;
    case ShapeType::Cylinder:
    case ShapeType::Capsule: k.a = o.shape.radius; k.b = 0.5 * o.shape.length; break;
    case ShapeType::Convex: k.polytope = o.shape.polytope.get(); break;  // no parameters: its planes and triangles
  }
  return k;
}

// The sphere hot loop (paper §6.1), VAMP-style: sphere centres as structure of arrays,
// spheres of one link and one radius stored contiguously as *groups* of 8 or 4 (padded by
// repeating the last sphere, which leaves every minimum unchanged), and one loop per
// obstacle shape, written with 4-double vectors (simd::D4) so that it vectorises without
// -ffast-math and no call, virtual dispatch or allocation sits inside it.
//
// Within a group every sphere has the same radius r, so the sphere with the smallest signed
// distance is the one whose centre has the smallest signed distance to the obstacle. The
// loop therefore minimises the shape's key (sphere_distance.hpp), a monotone function of the
// centre's signed distance that needs no square root for box, sphere and capsule obstacles,
// and one square root per group turns the minimum key back into a distance. The formulas
// are those of the single-precision lanes, with the depth inside kept (Inside::Depth).
constexpr std::size_t kLanes = 8;

using simd::D4;
namespace sd = sphere_distance;

// The shape of an obstacle kernel as a type, for the one dispatch on it outside the loops:
// f(Box<>{}) and so on. Convex kernels have no formula of sphere_distance.hpp (their distance
// is a loop over the polytope's faces, not a closed form): every caller handles them first.
template <class F>
inline decltype(auto) withShape(ShapeType type, F&& f) {
  switch (type) {
    case ShapeType::Box: return f(sd::Box<>{});
    case ShapeType::Sphere: return f(sd::Sphere<>{});
    case ShapeType::Cylinder: return f(sd::Cylinder<>{});
    case ShapeType::Capsule: break;
    case ShapeType::Convex: throw std::logic_error("withShape: convex kernels are handled by their callers");
  }
  return f(sd::Capsule<>{});
}

// A centre (wx, wy, wz) of the root frame in the obstacle frame.
template <class T>
struct LocalPoint {
  T x, y, z;
};
template <class T>
inline LocalPoint<T> toObstacleFrame(const ObstacleKernel& k, T wx, T wy, T wz) {
  const T dx = wx - k.t[0], dy = wy - k.t[1], dz = wz - k.t[2];
  return {k.r[0] * dx + k.r[1] * dy + k.r[2] * dz, k.r[3] * dx + k.r[4] * dy + k.r[5] * dz,
          k.r[6] * dx + k.r[7] * dy + k.r[8] * dz};
}

// The obstacle's shape parameters in every lane of T.
template <class T>
struct ShapeParameters {
  T a, b, c;
  explicit ShapeParameters(const ObstacleKernel& k)
      : a(simd::splat<T>(k.a)), b(simd::splat<T>(k.b)), c(simd::splat<T>(k.c)) {}
};

}  // namespace

struct DistanceEngine::Impl {
  // Spheres model: all spheres of all link slots, structure of arrays, link frame.
  std::vector<double> lx, ly, lz;
  std::size_t sphere_count = 0;         // without the padding
  std::vector<std::size_t> slot_begin;  // slot s owns spheres [slot_begin[s], slot_begin[s+1])
  // Group g: spheres [group_begin[g], group_begin[g + 1]) of one slot with one radius (the
  // largest of the group: radii equal to 1e-12 m are merged, and the largest keeps the
  // distance conservative); 8 spheres, or 4 for a remainder of 4 or fewer. group_radius is
  // padded to a multiple of 4 groups with radius 0.
  std::size_t group_count = 0;
  std::vector<std::size_t> group_begin;
  std::vector<double> group_radius;
  std::vector<std::size_t> slot_group_begin;  // slot s owns groups [slot_group_begin[s], [s+1])
  std::vector<ObstacleKernel> kernels;

  // The same spheres for the obstacle-lane loop of obstacleDistances() (sphere_lanes.hpp):
  // single precision, link frame, in runs of one radius; the obstacles that loop covers, one
  // per lane; and the bound on its rounding error (see placeObstacles()).
  struct Lanes {
    std::vector<float> x, y, z, run_radius, x4, y4, z4;
    std::vector<std::uint32_t> run_begin, run_begin4, slot_run_begin;
    std::vector<float> m[9], b[3], p[3];
    std::vector<lanes::LaneSegment> segments;
    std::vector<int> lane_obstacle;      // per lane; -1 for padding
    // At the current poses (placeObstacles()): laned[o] when obstacle o's lane serves it;
    // those lanes as runs of consecutive lanes holding consecutive obstacles (one run when
    // the obstacles are all of one shape and all served); the obstacles left to the
    // double-precision loop.
    std::vector<char> laned;
    struct LaneRun {
      std::size_t lane, obstacle, count;
    };
    std::vector<LaneRun> runs;
    std::vector<std::size_t> unlaned;
    double reach = 0.0;                 // [m] rho + P of the margin's derivation
    double budget = 0.0;                // [m] the largest margin an obstacle's lane may need
    double margin = 0.0;                // [m] |single - double precision result| <= margin
    lanes::Kernel kernel = nullptr;
    const char* float_name = "double";  // the kernel's name
    const char* kernel_name = "double"; // what serves the lanes' obstacles now

    lanes::SphereRuns sphereRuns() const {
      return {x.data(), y.data(), z.data(), run_begin.data(), x4.data(), y4.data(), z4.data(), run_begin4.data(),
              run_radius.data(), slot_run_begin.data(),
              slot_run_begin.empty() ? 0 : slot_run_begin.size() - 1};
    }
    lanes::ObstacleLanes obstacleLanes() const {
      lanes::ObstacleLanes o{};
      for (int i = 0; i < 9; ++i) o.m[i] = m[i].data();
      for (int i = 0; i < 3; ++i) o.b[i] = b[i].data(), o.p[i] = p[i].data();
      o.lanes = lane_obstacle.size();
      o.segments = segments.data();
      o.segment_count = segments.size();
      return o;
    }
  } lanes;

  // Self-collision by the sphere model (issue 15, sphere_tree.hpp): each slot's spheres as a
  // tree (link frame). A self pair with one link that does not move with the group has that
  // link's primitives, placed at the reference configuration (root frame): pair p owns
  // fixed_primitives[fixed_begin[p], fixed_begin[p + 1]), enclosed by the axis-aligned box
  // [fixed_lower[p], fixed_upper[p]], and moves slot fixed_slot[p] (-1 when both links move).
  std::vector<internal::SphereTree> slot_trees;
  // SegmentTravel (motion_bound.hpp): the group's joints as a tree; per (self pair, group
  // joint) the slot whose distances to the joint's axis count (-1 where the joint moves
  // neither link alone).
  JointTree joint_tree;
  std::vector<int> pair_joint_slot;
  // The self pairs' Eq. 10 coefficients again, a column per group joint ([j * pairs + p]),
  // for selfPairMotionBounds()' one vector loop over the pairs per joint.
  std::vector<double> pair_motion_columns;
  std::vector<internal::FixedPrimitive> fixed_primitives;
  std::vector<std::size_t> fixed_begin;
  std::vector<int> fixed_slot;
  std::vector<Eigen::Vector3d> fixed_lower, fixed_upper;
  // The obstacles as fixed primitives (at their current poses, placeObstacles()), for the
  // validity-only screen provesObstaclesApart(), and the boxes round them in the root frame,
  // structure of arrays padded to whole D4s with boxes far away.
  std::vector<internal::FixedPrimitive> obstacle_primitives;
  std::vector<double> obstacle_lx, obstacle_ly, obstacle_lz, obstacle_ux, obstacle_uy, obstacle_uz;
  // The first screen of the self checks (screenSelfPairs()), structure of arrays: pairs of two
  // slots (indices a, b, the sum of their trees' radii), pairs of a slot and a fixed link (the
  // slot, the box round the fixed link, the tree's radius), and the rest (no sphere model:
  // always looked at); each with its self pair's index.
  struct SelfScreen {
    std::vector<std::uint32_t> a, b, pair;
    std::vector<double> reach;
    std::vector<std::uint32_t> fixed_slot, fixed_pair;
    std::vector<double> lx, ly, lz, ux, uy, uz, fixed_reach;
    std::vector<std::uint32_t> other_pair;
    // The same screen for one state with the slots in the lanes (forEachSelfContact(),
    // selfPairScreenBounds()): contiguous loads of the trees' centres, no gather. A matrix of
    // `columns` columns (the slots padded to whole D4s): row a < slots holds, in column b,
    // each screened pair of slots a < b; row slots + f, in column s, each screened pair of slot
    // s and fixed link f (its box [box_lower[f], box_upper[f]]). In each place the pair's
    // reach (the radii that must fit), its square, and its index; -1 as the square where no
    // pair is screened (never near). `pair_at` lists each screened pair with its place.
    std::size_t columns = 0;
    std::vector<double> lane_reach, lane_reach2;
    std::vector<std::uint32_t> lane_pair;
    std::vector<Eigen::Vector3d> box_lower, box_upper;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pair_at;
  } screen;
  // The screened self pairs that one or two group joints move apart, tabulated over those
  // joints (pair_table.hpp): pair p's table is pair_tables[table_of_pair[p]], -1 for none.
  // Made at the first self query (tabulateSelfPairs()), under tables_mutex, and published by
  // tables_ready (release; every reader loads it with acquire first): an engine asked only
  // for obstacle distances never pays for them.
  std::vector<internal::PairTable> pair_tables;
  std::vector<std::int32_t> table_of_pair;
  std::vector<std::uint32_t> tabulated_pairs;  // the pairs with a table, in pair order
  std::atomic<bool> tables_ready{false};
  std::mutex tables_mutex;
  // The tabulated bound of pair p at q, -inf where it has no table or q is outside it.
  double tabulated(std::size_t p, const double* q) const {
    const std::int32_t t = table_of_pair[p];
    return t < 0 ? -kInf : pair_tables[static_cast<std::size_t>(t)].at(q);
  }

  // Exact model: one FCL geometry per primitive of every link with geometry.
  struct Primitive {
    int link;
    Eigen::Isometry3d link_T_shape;
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    double bounding_radius;
    const ConvexPolytope* polytope;  // a convex piece's own (owned by the link's shape), else null
  };
  std::vector<Primitive> primitives;
  std::vector<std::size_t> link_prim_begin, link_prim_end;  // per link index
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> obstacle_geometry;
  // The obstacles as FCL objects at their poses (placeObstacles()), shared by the workspaces:
  // queries only read them.
  std::vector<fcl::CollisionObjectd> obstacle_objects;
};

struct DistanceWorkspace::Data {
  std::vector<lanes::SlotPose> slot_pose;  // per slot, single precision, for the lane loop
  std::vector<float> lane_out;             // slots x lanes
  std::vector<std::size_t> recheck;        // pair_distance indices to redo in double precision
  std::vector<fcl::CollisionObjectd> primitives;  // per Impl::primitives, root frame
  std::vector<Eigen::Vector3d> primitive_centre;  // root frame
  // primitive_version[link]: the kinematics version a moving link's primitives were placed
  // at (0: at some other pose), so that the exact self checks place a link once per state.
  std::vector<std::uint64_t> primitive_version;
  // The centres of the slots' sphere trees in the root frame, at kinematics version
  // tree_version; the traversals' scratch space.
  std::vector<Eigen::Vector3d> tree_centre;
  std::vector<double> tree_x, tree_y, tree_z;  // the same, structure of arrays
  std::uint64_t tree_version = 0;
  std::vector<std::uint32_t> near_list;  // selfCollision()'s screen: the pairs it leaves
  std::vector<double> screen_gap;        // selfPairScreenBounds(): in SelfScreen's places
  // Several states per call (kStateLanes lanes): each lane's kinematics and its slots' tree
  // centres (lane_centre[l * slots + s], at lane_fk[l]'s version lane_version[l]); the same
  // centres with the lanes side by side (lane_x[s * 4 + l]); per self pair the lanes whose
  // screen left it unsettled (bit l), padded with zeros to whole 8-byte words.
  std::vector<GroupKinematics> lane_fk;
  std::vector<std::uint64_t> lane_version;
  std::vector<Eigen::Vector3d> lane_centre;
  std::vector<double> lane_x, lane_y, lane_z;
  std::vector<std::uint8_t> near_lanes;
  std::vector<JointAxis> axes;  // axisDistances(): per group joint, root frame
  internal::Traversal traversal;
};

namespace {
// Part of the covering tolerance set aside for the rounding of the single-precision loop.
double floatAllowance(double tolerance) { return std::min(2e-4, 0.1 * tolerance); }

// The float nearest above v (radii are subtracted: rounding them up keeps results low).
float roundedUp(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// The rounding error of the obstacle-lane loop (sphere_lanes.hpp), and the margin that
// obstacleDistances() subtracts from its results so that they stay conservative.
//
// With u = 2^-24 (single precision) and lengths in metres, let rho bound |c| for the sphere
// centres c in their link frames, P bound |p| for the origins of the slots' links in the
// root frame (any configuration), and, for an obstacle in the lanes, T = |t| its origin and
// S its bounding radius; L = rho + P + T + S. To first order in u:
//  - rounding the rotations (entries <= 1) and forming A = m R moves each entry of A by
//    <= 8u, so A c moves by <= 24u rho per coordinate;
//  - e = m p + b moves by <= 8u P + 2u T per coordinate, and the three sums of A c + e add
//    <= 3u L; the centre in the obstacle frame moves by <= sqrt(3) (27 rho + 11 P + 5 T) u,
//    less than 47u L;
//  - the distance to the shape is 1-Lipschitz in that point, and its own evaluation (a
//    difference, squares, a sum, a square root, the radius) adds <= 6u L.
// So the error is below 53u L. The margin is 128u L + 1e-9 (the 1e-9 for the radii), more
// than twice the estimate; DistanceEngine tests measure the real differences against the
// double-precision loop. An obstacle's lane serves it only while its margin stays within
// half of floatAllowance(); the rest (obstacles many metres away) keep the double loop.
constexpr double kUnitRoundoff = 0x1p-24;
constexpr double kMarginFactor = 128.0;

// The lanes' layout, which the obstacle poses do not change: every obstacle of every closed-
// form shape gets a lane (boxes first, then spheres, cylinders, capsules, each in obstacle
// order, each shape's lanes padded to whole blocks), and the loop that serves them is chosen
// once. placeObstacles() fills in the poses. Convex obstacles get none: their distance is a
// loop over the polytope's faces, not one formula per lane, so they stay unlaned and the
// double-precision loop serves them (convexSlotDistance()).
void layoutLanes(const RobotModel& model, const std::vector<int>& link_slots, const std::vector<Obstacle>& obstacles,
                 const DistanceEngineOptions& options, DistanceEngine::Impl& im) {
  auto& ln = im.lanes;
  // P: along the chain, each joint origin adds at most its offset (rotations keep lengths),
  // a prismatic joint its travel as well.
  const auto& links = model.links();
  std::vector<double> reach(links.size(), 0.0);
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Link& l = links[i];
    if (l.parent < 0) continue;
    reach[i] = reach[static_cast<std::size_t>(l.parent)] + l.parent_T_joint.translation().norm();
    if (l.joint_type == JointType::Prismatic) {
      const JointLimits& lim = model.joints()[static_cast<std::size_t>(l.joint)].limits;
      reach[i] += std::max(std::abs(lim.lower), std::abs(lim.upper));
    }
  }
  double p_bound = 0.0;
  for (int li : link_slots) p_bound = std::max(p_bound, reach[static_cast<std::size_t>(li)]);
  double rho = 0.0;
  for (std::size_t i = 0; i < ln.x.size(); ++i) {
    rho = std::max(rho, std::sqrt(double(ln.x[i]) * ln.x[i] + double(ln.y[i]) * ln.y[i] + double(ln.z[i]) * ln.z[i]));
  }
  ln.reach = rho + p_bound;
  ln.budget = 0.5 * floatAllowance(options.sphere_tolerance);
  ln.laned.assign(obstacles.size(), 0);
  ln.runs.reserve(obstacles.size());
  ln.unlaned.reserve(obstacles.size());
  if (link_slots.empty()) return;  // nothing to measure: no lanes

  const ShapeType order[] = {ShapeType::Box, ShapeType::Sphere, ShapeType::Cylinder, ShapeType::Capsule};
  const lanes::LaneShape lane_shape[] = {lanes::LaneShape::Box, lanes::LaneShape::Sphere, lanes::LaneShape::Cylinder,
                                         lanes::LaneShape::Capsule};
  for (int k = 0; k < 4; ++k) {
    const std::size_t begin = ln.lane_obstacle.size();
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      if (obstacles[o].shape.type != order[k]) continue;
      const ObstacleKernel& kernel = im.kernels[o];
      ln.p[0].push_back(static_cast<float>(kernel.a));
      ln.p[1].push_back(static_cast<float>(kernel.b));
      ln.p[2].push_back(static_cast<float>(kernel.c));
      ln.lane_obstacle.push_back(static_cast<int>(o));
    }
    if (ln.lane_obstacle.size() == begin) continue;
    const std::size_t used = ln.lane_obstacle.size() - begin;
    while ((ln.lane_obstacle.size() - begin) % lanes::kLaneBlock != 0) {
      for (int i = 0; i < 3; ++i) ln.p[i].push_back(0.1f);
      ln.lane_obstacle.push_back(-1);
    }
    ln.segments.push_back({lane_shape[k], begin, ln.lane_obstacle.size(), used});
  }
  for (auto& m : ln.m) m.assign(ln.lane_obstacle.size(), 0.0f);  // placeObstacles() fills these
  for (auto& b : ln.b) b.assign(ln.lane_obstacle.size(), 0.0f);
  if (ln.segments.empty()) return;
  if (options.allow_avx512) ln.kernel = lanes::avx512Kernel();
  ln.float_name = ln.kernel ? "float-avx512" : "float-portable";
  if (!ln.kernel) ln.kernel = &lanes::portableKernel;
}

// The smallest half-extent of a primitive: how thin it is (a convex piece: +inf, it keeps the
// engine's tolerance).
double halfThickness(const Shape& shape) {
  switch (shape.type) {
    case ShapeType::Box: return 0.5 * shape.size.minCoeff();
    case ShapeType::Sphere:
    case ShapeType::Capsule: return shape.radius;
    case ShapeType::Cylinder: return std::min(shape.radius, 0.5 * shape.length);
    case ShapeType::Convex: break;
  }
  return std::numeric_limits<double>::infinity();
}

// Everything derived from the obstacle poses: the obstacles' kernels (the double-precision
// loop, the recheck and the bounds), their lanes (an obstacle is served by its lane only
// while its margin stays within the budget; otherwise its lane holds padding and the double
// loop serves it), the margin, and the FCL objects of the exact model. Both the constructor
// and setObstaclePoses() place the obstacles with this function, so that a moved engine and
// one built at the new poses hold the same numbers. No allocation.
void placeObstacles(const std::vector<Obstacle>& obstacles, DistanceEngine::Impl& im) {
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    im.kernels[o] = makeKernel(obstacles[o]);
    im.obstacle_objects[o].setTransform(obstacles[o].root_T_obstacle);
    im.obstacle_objects[o].computeAABB();
    im.obstacle_primitives[o] = internal::makeFixedPrimitive(obstacles[o].shape, obstacles[o].root_T_obstacle);
    const internal::FixedPrimitive& f = im.obstacle_primitives[o];
    im.obstacle_lx[o] = f.root_lower.x(), im.obstacle_ly[o] = f.root_lower.y(), im.obstacle_lz[o] = f.root_lower.z();
    im.obstacle_ux[o] = f.root_upper.x(), im.obstacle_uy[o] = f.root_upper.y(), im.obstacle_uz[o] = f.root_upper.z();
  }
  auto& ln = im.lanes;
  auto marginFor = [&](double extent) { return kMarginFactor * kUnitRoundoff * (ln.reach + extent) + 1e-9; };
  double widest = 0.0;  // largest T + S among the obstacles the lanes serve
  std::fill(ln.laned.begin(), ln.laned.end(), 0);
  for (std::size_t lane = 0; lane < ln.lane_obstacle.size(); ++lane) {
    const int index = ln.lane_obstacle[lane];
    const auto o = static_cast<std::size_t>(index);
    const double extent =
        index < 0 ? 0.0 : obstacles[o].root_T_obstacle.translation().norm() + obstacles[o].shape.boundingRadius();
    if (index < 0 || !(marginFor(extent) <= ln.budget)) {  // also catches an infinite reach or pose
      // Padding, far away; never read back.
      for (int i = 0; i < 9; ++i) ln.m[i][lane] = i % 4 == 0 ? 1.0f : 0.0f;
      for (int i = 0; i < 3; ++i) ln.b[i][lane] = 1.0e6f;
      continue;
    }
    widest = std::max(widest, extent);
    ln.laned[o] = 1;
    const ObstacleKernel& kernel = im.kernels[o];
    const Eigen::Vector3d t(kernel.t[0], kernel.t[1], kernel.t[2]);
    for (int i = 0; i < 9; ++i) ln.m[i][lane] = static_cast<float>(kernel.r[i]);
    for (int i = 0; i < 3; ++i) {
      ln.b[i][lane] = static_cast<float>(-(kernel.r[3 * i] * t.x() + kernel.r[3 * i + 1] * t.y() + kernel.r[3 * i + 2] * t.z()));
    }
  }
  ln.runs.clear();
  for (std::size_t lane = 0; lane < ln.lane_obstacle.size(); ++lane) {
    const int o = ln.lane_obstacle[lane];
    if (o < 0 || !ln.laned[static_cast<std::size_t>(o)]) continue;
    const auto obstacle = static_cast<std::size_t>(o);
    if (!ln.runs.empty() && ln.runs.back().lane + ln.runs.back().count == lane &&
        ln.runs.back().obstacle + ln.runs.back().count == obstacle) {
      ++ln.runs.back().count;
    } else {
      ln.runs.push_back({lane, obstacle, 1});
    }
  }
  ln.unlaned.clear();
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    if (!ln.laned[o]) ln.unlaned.push_back(o);
  }
  ln.margin = marginFor(widest);
  ln.kernel_name = ln.runs.empty() ? "double" : ln.float_name;
}
}  // namespace

DistanceEngine::DistanceEngine(const RobotModel& model, const JointGroup& group, std::vector<Obstacle> obstacles,
                               const std::vector<SelfCollisionExemption>& exemptions, DistanceEngineOptions options)
    : model_(model), group_(group), obstacles_(std::move(obstacles)), options_(std::move(options)),
      impl_(std::make_unique<Impl>()) {
  if (!(options_.sphere_tolerance > 0.0) || !std::isfinite(options_.sphere_tolerance)) {
    throw std::invalid_argument("sphere tolerance must be a positive number of metres");
  }
  if (!(options_.thin_part_tolerance > 0.0) || !std::isfinite(options_.thin_part_tolerance)) {
    throw std::invalid_argument("thin-part tolerance must be a positive number of metres");
  }
  if (!(options_.exact_below >= 0.0) || !std::isfinite(options_.exact_below)) {
    throw std::invalid_argument("the exact-below distance must be a non-negative number of metres");
  }
  const auto& links = model.links();
  for (int li : group.movingLinks()) {
    if (!links[static_cast<std::size_t>(li)].collisions.empty()) link_slots_.push_back(li);
  }
  self_pairs_ = safeplan::selfCollisionPairs(model, group, exemptions);

  for (const auto& [a, b] : self_pairs_) {
    auto slot_of = [&](int link) {
      const auto it = std::find(link_slots_.begin(), link_slots_.end(), link);
      return it == link_slots_.end() ? -1 : static_cast<int>(it - link_slots_.begin());
    };
    self_pair_slots_.emplace_back(slot_of(a), slot_of(b));
  }

  Impl& im = *impl_;
  // The covers keep a little of the tolerance for the rounding of the single-precision loop
  // (placeObstacles()), so that its results too are at most the tolerance below the exact ones.
  const double cover_tolerance = options_.sphere_tolerance - floatAllowance(options_.sphere_tolerance);
  const double thin_cover_tolerance = options_.thin_part_tolerance - floatAllowance(options_.thin_part_tolerance);
  for (int li : link_slots_) {
    im.slot_begin.push_back(im.lx.size());
    im.slot_group_begin.push_back(im.group_count);
    im.lanes.slot_run_begin.push_back(static_cast<std::uint32_t>(im.lanes.run_radius.size()));
    std::vector<LocalSphere> spheres;  // this link's spheres, link frame
    for (const CollisionPrimitive& prim : links[static_cast<std::size_t>(li)].collisions) {
      const double tolerance = halfThickness(prim.shape) < options_.sphere_tolerance
                                   ? std::min(cover_tolerance, thin_cover_tolerance)
                                   : cover_tolerance;
      for (const LocalSphere& s : coverWithSpheres(prim.shape, tolerance)) {
        spheres.push_back({prim.link_T_shape * s.center, s.radius});
      }
    }
    appendMotionCoefficients(model, group, li, spheres, motion_coefficients_);
    im.slot_trees.push_back(internal::makeSphereTree(spheres));
    std::stable_sort(spheres.begin(), spheres.end(),
                     [](const LocalSphere& a, const LocalSphere& b) { return a.radius < b.radius; });
    for (std::size_t first = 0; first < spheres.size();) {
      std::size_t last = first + 1;
      while (last < spheres.size() && spheres[last].radius - spheres[first].radius <= 1e-12) ++last;
      const double radius = spheres[last - 1].radius;
      im.lanes.run_begin.push_back(static_cast<std::uint32_t>(im.lanes.x.size()));
      im.lanes.run_radius.push_back(roundedUp(radius));
      im.lanes.run_begin4.push_back(static_cast<std::uint32_t>(im.lanes.x4.size()));
      for (std::size_t i = first; i < last; ++i) {
        im.lanes.x.push_back(static_cast<float>(spheres[i].center.x()));
        im.lanes.y.push_back(static_cast<float>(spheres[i].center.y()));
        im.lanes.z.push_back(static_cast<float>(spheres[i].center.z()));
      }
      for (std::size_t i = first; i < first + (last - first + 3) / 4 * 4; ++i) {
        const Eigen::Vector3d& c = spheres[std::min(i, last - 1)].center;
        im.lanes.x4.push_back(static_cast<float>(c.x()));
        im.lanes.y4.push_back(static_cast<float>(c.y()));
        im.lanes.z4.push_back(static_cast<float>(c.z()));
      }
      for (std::size_t chunk = first; chunk < last; chunk += kLanes) {
        const std::size_t n = std::min(kLanes, last - chunk);
        const std::size_t lanes = n <= kLanes / 2 ? kLanes / 2 : kLanes;
        im.group_begin.push_back(im.lx.size());
        for (std::size_t i = 0; i < lanes; ++i) {
          const LocalSphere& c = spheres[chunk + std::min(i, n - 1)];
          im.lx.push_back(c.center.x());
          im.ly.push_back(c.center.y());
          im.lz.push_back(c.center.z());
        }
        im.sphere_count += n;
        im.group_radius.push_back(radius);
        ++im.group_count;
      }
      first = last;
    }
  }
  // Eq. 10 for a self pair, relative: a joint above both links moves them as one rigid
  // body and leaves their distance; only the joints below their common ancestor count, each
  // with the coefficient of the link it moves. So a hand and the wrist it turns on are
  // bounded by w2 alone, not by every joint of the arm twice.
  const std::size_t dof = group.dof();
  for (std::size_t p = 0; p < self_pairs_.size(); ++p) {
    const auto [a, b] = self_pairs_[p];
    const auto [sa, sb] = self_pair_slots_[p];
    for (std::size_t j = 0; j < dof; ++j) {
      const bool above_a = group.jointMoves(j, a, model), above_b = group.jointMoves(j, b, model);
      double c = 0.0;
      if (sa >= 0 && above_a && !above_b) c += motion_coefficients_[static_cast<std::size_t>(sa) * dof + j];
      if (sb >= 0 && above_b && !above_a) c += motion_coefficients_[static_cast<std::size_t>(sb) * dof + j];
      self_pair_motion_coefficients_.push_back(c);
      im.pair_joint_slot.push_back(sa >= 0 && above_a && !above_b ? sa : sb >= 0 && above_b && !above_a ? sb : -1);
    }
  }
  im.pair_motion_columns.resize(self_pair_motion_coefficients_.size());
  for (std::size_t p = 0; p < self_pairs_.size(); ++p) {
    for (std::size_t j = 0; j < dof; ++j) {
      im.pair_motion_columns[j * self_pairs_.size() + p] = self_pair_motion_coefficients_[p * dof + j];
    }
  }
  im.joint_tree = makeJointTree(model, group);
  im.slot_begin.push_back(im.lx.size());
  im.slot_group_begin.push_back(im.group_count);
  im.group_begin.push_back(im.lx.size());
  im.lanes.run_begin.push_back(static_cast<std::uint32_t>(im.lanes.x.size()));
  im.lanes.run_begin4.push_back(static_cast<std::uint32_t>(im.lanes.x4.size()));
  im.lanes.slot_run_begin.push_back(static_cast<std::uint32_t>(im.lanes.run_radius.size()));
  while (im.group_radius.size() % 4 != 0) im.group_radius.push_back(0.0);
  {
    GroupKinematics reference(model, group, options_.reference);
    for (std::size_t p = 0; p < self_pairs_.size(); ++p) {
      im.fixed_begin.push_back(im.fixed_primitives.size());
      const auto [sa, sb] = self_pair_slots_[p];
      const int fixed_link = sa >= 0 && sb < 0 ? self_pairs_[p].second : (sb >= 0 && sa < 0 ? self_pairs_[p].first : -1);
      im.fixed_slot.push_back(fixed_link < 0 ? -1 : (sa >= 0 ? sa : sb));
      // The box round the fixed link (root frame, axis-aligned): round its primitives' boxes.
      Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
      if (fixed_link >= 0) {
        for (const CollisionPrimitive& prim : links[static_cast<std::size_t>(fixed_link)].collisions) {
          im.fixed_primitives.push_back(internal::makeFixedPrimitive(prim.shape, reference.rootTLink(fixed_link) * prim.link_T_shape));
          const internal::FixedPrimitive& f = im.fixed_primitives.back();
          const bool first = im.fixed_primitives.size() == im.fixed_begin.back() + 1;
          lo = first ? f.root_lower : lo.cwiseMin(f.root_lower);
          hi = first ? f.root_upper : hi.cwiseMax(f.root_upper);
        }
      }
      im.fixed_lower.push_back(lo);
      im.fixed_upper.push_back(hi);
    }
    im.fixed_begin.push_back(im.fixed_primitives.size());
  }
  for (std::size_t p = 0; p < self_pairs_.size(); ++p) {
    auto& sc = im.screen;
    const auto [sa, sb] = self_pair_slots_[p];
    if (sa >= 0 && sb >= 0 && !im.slot_trees[static_cast<std::size_t>(sa)].empty() &&
        !im.slot_trees[static_cast<std::size_t>(sb)].empty()) {
      const double reach = im.slot_trees[static_cast<std::size_t>(sa)].radius() + im.slot_trees[static_cast<std::size_t>(sb)].radius();
      sc.a.push_back(static_cast<std::uint32_t>(sa));
      sc.b.push_back(static_cast<std::uint32_t>(sb));
      sc.reach.push_back(reach);
      sc.pair.push_back(static_cast<std::uint32_t>(p));
    } else if (const int slot = im.fixed_slot[p]; slot >= 0 && !im.slot_trees[static_cast<std::size_t>(slot)].empty()) {
      const double reach = im.slot_trees[static_cast<std::size_t>(slot)].radius();
      sc.fixed_slot.push_back(static_cast<std::uint32_t>(slot));
      sc.lx.push_back(im.fixed_lower[p].x()), sc.ly.push_back(im.fixed_lower[p].y()), sc.lz.push_back(im.fixed_lower[p].z());
      sc.ux.push_back(im.fixed_upper[p].x()), sc.uy.push_back(im.fixed_upper[p].y()), sc.uz.push_back(im.fixed_upper[p].z());
      sc.fixed_reach.push_back(reach);
      sc.fixed_pair.push_back(static_cast<std::uint32_t>(p));
    } else {
      sc.other_pair.push_back(static_cast<std::uint32_t>(p));
    }
  }
  {
    auto& sc = im.screen;
    const std::size_t m = (link_slots_.size() + 3) / 4 * 4, n_slots = link_slots_.size();
    sc.columns = m;
    auto place = [&](std::size_t at, std::uint32_t pair, double reach) {
      if (sc.lane_reach.size() < at + 1) {
        const std::size_t rows = at / m + 1;
        sc.lane_reach.resize(rows * m, 0.0);
        sc.lane_reach2.resize(rows * m, -1.0);
        sc.lane_pair.resize(rows * m, 0);
      }
      sc.lane_reach[at] = reach;
      sc.lane_reach2[at] = reach * reach;
      sc.lane_pair[at] = pair;
      sc.pair_at.emplace_back(pair, static_cast<std::uint32_t>(at));
    };
    sc.lane_reach.assign(n_slots * m, 0.0);
    sc.lane_reach2.assign(n_slots * m, -1.0);
    sc.lane_pair.assign(n_slots * m, 0);
    for (std::size_t i = 0; i < sc.pair.size(); ++i) place(std::min(sc.a[i], sc.b[i]) * m + std::max(sc.a[i], sc.b[i]), sc.pair[i], sc.reach[i]);
    std::vector<int> box_of_link(links.size(), -1);
    for (std::size_t i = 0; i < sc.fixed_pair.size(); ++i) {
      const std::uint32_t p = sc.fixed_pair[i];
      const auto [sa, sb] = self_pair_slots_[p];
      const auto fixed_link = static_cast<std::size_t>(sa >= 0 ? self_pairs_[p].second : self_pairs_[p].first);
      if (box_of_link[fixed_link] < 0) {
        box_of_link[fixed_link] = static_cast<int>(sc.box_lower.size());
        sc.box_lower.push_back(im.fixed_lower[p]);
        sc.box_upper.push_back(im.fixed_upper[p]);
      }
      place((n_slots + static_cast<std::size_t>(box_of_link[fixed_link])) * m + sc.fixed_slot[i], p, sc.fixed_reach[i]);
    }
    sc.lane_reach.resize((n_slots + sc.box_lower.size()) * m, 0.0);
    sc.lane_reach2.resize((n_slots + sc.box_lower.size()) * m, -1.0);
    sc.lane_pair.resize((n_slots + sc.box_lower.size()) * m, 0);
  }
  im.obstacle_objects.reserve(obstacles_.size());
  im.obstacle_primitives.resize(obstacles_.size());
  {
    const std::size_t padded = (obstacles_.size() + 3) / 4 * 4;  // far boxes pad to whole D4s
    for (auto* v : {&im.obstacle_lx, &im.obstacle_ly, &im.obstacle_lz}) v->assign(padded, 1e6);
    for (auto* v : {&im.obstacle_ux, &im.obstacle_uy, &im.obstacle_uz}) v->assign(padded, 1e6 + 1.0);
  }
  for (const Obstacle& o : obstacles_) {
    im.kernels.push_back(makeKernel(o));
    im.obstacle_geometry.push_back(makeFclGeometry(o.shape));
    im.obstacle_objects.emplace_back(im.obstacle_geometry.back());
  }
  layoutLanes(model, link_slots_, obstacles_, options_, im);
  placeObstacles(obstacles_, im);
  im.link_prim_begin.assign(links.size(), 0);
  im.link_prim_end.assign(links.size(), 0);
  for (std::size_t li = 0; li < links.size(); ++li) {
    im.link_prim_begin[li] = im.primitives.size();
    for (const CollisionPrimitive& prim : links[li].collisions) {
      im.primitives.push_back({static_cast<int>(li), prim.link_T_shape, makeFclGeometry(prim.shape),
                               prim.shape.boundingRadius(),
                               prim.shape.type == ShapeType::Convex ? prim.shape.polytope.get() : nullptr});
    }
    im.link_prim_end[li] = im.primitives.size();
  }
  im.table_of_pair.assign(self_pairs_.size(), -1);
}

namespace {
// Which pairs are worth a table: those the first screen leaves in at least a tenth of 256
// states spread over the joint limits (the Kronecker sequence below: no random generator, the
// same states every time). On Baxter these are each arm's lower shoulder against the torso
// and the head, and the elbow's cover against the torso, the head, the upper shoulder and
// the forearm's cover; tabulating every pair that two joints move apart took 0.1-0.2 s.
constexpr std::size_t kSelectionStates = 256;
constexpr double kTableWhenNear = 0.1;
// [m] The tables' cells (pair_table.hpp) are as narrow as keeps each joint's share of Eq. 10's
// travel from a cell's centre to its corners at 8 mm: a pair within 16 mm is left to the
// descent, as it is near contact anyway. At most 8192 cells a pair (32 KB).
constexpr double kTableTravelPerJoint = 0.008;
constexpr std::size_t kTableMaxCells = 8192;
// [m] Each cell's bound refined as far as this beyond the travel it must cover: the screens
// need a positive bound, the segment proofs one above a short segment's travel.
constexpr double kTableNeed = 0.01;

// State k of the selection: joint j at the fraction frac(k sqrt(p_j)) of its range (p_j the
// j-th prime), [-pi, pi] for a joint without limits.
void selectionState(std::size_t k, const JointGroup& group, double* q) {
  static constexpr double kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71};
  constexpr std::size_t kCount = sizeof(kPrimes) / sizeof(kPrimes[0]);
  for (std::size_t j = 0; j < group.dof(); ++j) {
    double lo = group.lowerLimits()[static_cast<Eigen::Index>(j)], hi = group.upperLimits()[static_cast<Eigen::Index>(j)];
    if (!std::isfinite(lo) || !std::isfinite(hi)) lo = -M_PI, hi = M_PI;
    const double step = std::sqrt(kPrimes[j % kCount]) + static_cast<double>(j / kCount);
    const double t = static_cast<double>(k + 1) * step;
    q[j] = lo + (t - std::floor(t)) * (hi - lo);
  }
}
}  // namespace

void DistanceEngine::ensureSelfPairTables() const {
  if (!impl_->tables_ready.load(std::memory_order_acquire)) tabulateSelfPairs();
}

void DistanceEngine::tabulateSelfPairs() const {
  Impl& im = *impl_;
  const std::lock_guard<std::mutex> lock(im.tables_mutex);
  if (im.tables_ready.load(std::memory_order_relaxed)) return;  // another thread made them
  const std::size_t dof = group_.dof(), n_pairs = self_pairs_.size();
  DistanceWorkspace ws(*this);
  // How often the first screen leaves each pair, over the selection's states.
  std::vector<std::size_t> near(n_pairs, 0);
  {
    std::vector<double> q(dof), screen(n_pairs);
    for (std::size_t k = 0; k < kSelectionStates; ++k) {
      selectionState(k, group_, q.data());
      screenSelfPairs(q.data(), ws, screen.data());
      for (std::size_t p = 0; p < n_pairs; ++p) near[p] += screen[p] <= 0.0 ? 1 : 0;
    }
  }
  std::vector<bool> screened(n_pairs, false);
  for (const std::uint32_t p : im.screen.pair) screened[p] = true;
  for (const std::uint32_t p : im.screen.fixed_pair) screened[p] = true;
  const auto& links = model_.links();
  std::vector<Eigen::Vector3d> centres(link_slots_.size(), Eigen::Vector3d::Zero());
  // Every joint held at the reference (the group's at the middle of their limits, which move
  // neither link of a pair relative to the other beyond its table's joints); each table starts
  // from the links' poses there and overwrites, per cell, only its own links below its joints
  // (a table that began where the last one left its links would see a child posed for
  // another parent).
  Eigen::VectorXd held = options_.reference.size() > 0 ? options_.reference
                                                        : Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model_.joints().size()));
  for (std::size_t j = 0; j < dof; ++j) {
    const double lo = group_.lowerLimits()[static_cast<Eigen::Index>(j)], hi = group_.upperLimits()[static_cast<Eigen::Index>(j)];
    held[group_.modelJointIndices()[j]] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : 0.0;
  }
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t p = 0; p < n_pairs; ++p) {
    if (!screened[p] || static_cast<double>(near[p]) < kTableWhenNear * static_cast<double>(kSelectionStates)) continue;
    const auto [a, b] = self_pairs_[p];
    std::vector<internal::TabulatedJoint> joints;
    bool finite = true;
    for (std::size_t j = 0; j < dof; ++j) {
      // The joints below the links' common ancestor, as the pair's Eq. 10 coefficients count them.
      if (group_.jointMoves(j, a, model_) == group_.jointMoves(j, b, model_)) continue;
      const double lo = group_.lowerLimits()[static_cast<Eigen::Index>(j)], hi = group_.upperLimits()[static_cast<Eigen::Index>(j)];
      finite = finite && std::isfinite(lo) && std::isfinite(hi) && lo < hi;
      joints.push_back({static_cast<std::uint32_t>(j), lo, hi, self_pair_motion_coefficients_[p * dof + j]});
    }
    if (joints.empty() || joints.size() > 2 || !finite) continue;
    // The poses of the pair's moving links from the table's joints alone: each composed, per
    // cell, down the links from the first one a table joint moves, onto that link's parent at
    // `held` (the whole arm's kinematics per cell had been a third of the tables' making).
    const int model_joint[2] = {group_.modelJointIndices()[joints[0].index], group_.modelJointIndices()[joints.back().index]};
    std::vector<int> path[2];
    for (int side = 0; side < 2; ++side) {
      const int link = side == 0 ? a : b;
      if (!group_.moves(link)) continue;
      std::vector<int> up;  // from the link up to the first link a table joint moves
      for (int l = link; l >= 0; l = links[static_cast<std::size_t>(l)].parent) {
        up.push_back(l);
        const int j = links[static_cast<std::size_t>(l)].joint;
        if (j == model_joint[0] || j == model_joint[1]) path[side] = up;
      }
      std::reverse(path[side].begin(), path[side].end());
    }
    model_.computeLinkPoses(held, poses);
    // Plain copies, not a structured binding: the lambda below captures them (C++20 allows
    // capturing a binding, clang 14, which builds the fuzzers, does not).
    const int sa = self_pair_slots_[p].first, sb = self_pair_slots_[p].second;
    im.pair_tables.push_back(internal::makePairTable(joints, kTableTravelPerJoint, kTableMaxCells, kTableNeed, [&](double q0, double q1, double need) {
      for (int side = 0; side < 2; ++side) {
        for (const int l : path[side]) {
          const Link& link = links[static_cast<std::size_t>(l)];
          // A one-joint table has model_joint[1] == model_joint[0]: q0 is taken first.
          const double value = link.joint == model_joint[0]   ? q0
                               : link.joint == model_joint[1] ? q1
                               : link.joint >= 0              ? held[link.joint]
                                                              : 0.0;
          poses[static_cast<std::size_t>(l)] = poses[static_cast<std::size_t>(link.parent)] * model_.parentTLink(l, value);
        }
      }
      for (const int slot : {sa, sb}) {
        if (slot < 0) continue;
        const auto s = static_cast<std::size_t>(slot);
        centres[s] = poses[static_cast<std::size_t>(link_slots_[s])] * im.slot_trees[s].centre();
      }
      return selfSphereBoundAt(p, poses.data(), centres.data(), ws, need);
    }));
    im.table_of_pair[p] = static_cast<std::int32_t>(im.pair_tables.size() - 1);
    im.tabulated_pairs.push_back(static_cast<std::uint32_t>(p));
  }
  im.tables_ready.store(true, std::memory_order_release);
}

DistanceEngine::~DistanceEngine() = default;

void DistanceEngine::setObstaclePoses(const std::vector<Eigen::Isometry3d>& root_T_obstacle) {
  if (root_T_obstacle.size() != obstacles_.size()) {
    throw std::invalid_argument("setObstaclePoses: " + std::to_string(root_T_obstacle.size()) + " poses for " +
                                std::to_string(obstacles_.size()) + " obstacles");
  }
  for (std::size_t o = 0; o < obstacles_.size(); ++o) obstacles_[o].root_T_obstacle = root_T_obstacle[o];
  placeObstacles(obstacles_, *impl_);
}

std::size_t DistanceEngine::sphereCount() const { return impl_->sphere_count; }
const char* DistanceEngine::sphereLoopName() const { return impl_->lanes.kernel_name; }
double DistanceEngine::singlePrecisionMargin() const { return impl_->lanes.margin; }

std::unique_ptr<DistanceWorkspace> DistanceEngine::makeWorkspace() const {
  return std::make_unique<DistanceWorkspace>(*this);
}

DistanceWorkspace::DistanceWorkspace(const DistanceEngine& engine)
    : kinematics_(engine.model(), engine.group(), engine.referenceConfiguration()), data_(std::make_unique<Data>()) {
  const auto& im = *engine.impl_;
  data_->slot_pose.resize(engine.linkSlots().size());
  data_->lane_out.resize(engine.linkSlots().size() * im.lanes.lane_obstacle.size());
  data_->recheck.reserve(engine.linkSlots().size() * engine.obstacles().size());
  data_->primitives.reserve(im.primitives.size());
  for (const auto& p : im.primitives) data_->primitives.emplace_back(p.geometry);
  data_->primitive_centre.resize(im.primitives.size());
  data_->primitive_version.assign(engine.model().links().size(), 0);
  data_->tree_centre.resize(engine.linkSlots().size());
  // Padded to whole D4s (SelfScreen::columns) for the single-state screen; the padding's
  // columns are never near.
  data_->tree_x.resize(im.screen.columns);
  data_->tree_y.resize(im.screen.columns);
  data_->tree_z.resize(im.screen.columns);
  data_->near_list.resize(engine.selfCollisionPairs().size());
  constexpr std::size_t kL = DistanceEngine::kStateLanes;
  data_->lane_fk.reserve(kL);
  for (std::size_t l = 0; l < kL; ++l) {
    data_->lane_fk.emplace_back(engine.model(), engine.group(), engine.referenceConfiguration());
  }
  data_->lane_version.assign(kL, 0);
  data_->lane_centre.resize(kL * engine.linkSlots().size());
  data_->lane_x.resize(kL * engine.linkSlots().size());
  data_->lane_y.resize(kL * engine.linkSlots().size());
  data_->lane_z.resize(kL * engine.linkSlots().size());
  data_->near_lanes.resize((engine.selfCollisionPairs().size() + 7) / 8 * 8);
  data_->screen_gap.assign(im.screen.lane_reach.size(), 0.0);
  data_->axes.resize(engine.group().dof());
  data_->traversal.pairs.reserve(256);
  data_->traversal.nodes.reserve(256);
  // Links that do not move with the group keep these poses (the reference configuration).
  for (std::size_t p = 0; p < im.primitives.size(); ++p) {
    const Eigen::Isometry3d pose = kinematics_.rootTLink(im.primitives[p].link) * im.primitives[p].link_T_shape;
    data_->primitives[p].setTransform(pose);
    data_->primitive_centre[p] = pose.translation();
  }
}

DistanceWorkspace::~DistanceWorkspace() = default;

namespace {
// The kernel of obstacle k for points given in a link's frame: root_T_link folded into the
// obstacle's transform, so that toObstacleFrame() takes a sphere's centre in the link frame
// straight to the obstacle's (r' = R_k R_link, t' = R_link^T (t_k - t_link): r' (c - t') =
// R_k (R_link c + t_link - t_k)). One transform per sphere and pair instead of one into the
// root frame and one out of it, and nothing placed: the double-precision pair distances of
// Algorithm 4's bisection had spent more on placing the spheres than on measuring them.
ObstacleKernel inLinkFrame(const ObstacleKernel& k, const Eigen::Isometry3d& root_T_link) {
  ObstacleKernel f = k;
  const Eigen::Matrix3d r = root_T_link.linear();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) f.r[3 * i + j] = k.r[3 * i] * r(0, j) + k.r[3 * i + 1] * r(1, j) + k.r[3 * i + 2] * r(2, j);
  }
  const Eigen::Vector3d t = r.transpose() * (Eigen::Vector3d(k.t[0], k.t[1], k.t[2]) - root_T_link.translation());
  for (int i = 0; i < 3; ++i) f.t[i] = t[i];
  return f;
}

// The exact model's distance of one link (all its primitives, placed at root_T_link) to one
// obstacle.
double exactLinkDistance(const DistanceEngine::Impl& im, const Eigen::Isometry3d& root_T_link, int link,
                         std::size_t obstacle, DistanceWorkspace::Data& d) {
  const auto li = static_cast<std::size_t>(link);
  double m = kInf;
  d.primitive_version[li] = 0;  // placed at the caller's pose
  for (std::size_t p = im.link_prim_begin[li]; p < im.link_prim_end[li]; ++p) {
    d.primitives[p].setTransform(root_T_link * im.primitives[p].link_T_shape);
    m = std::min(m, fclSignedDistance(d.primitives[p], im.obstacle_objects[obstacle]));
  }
  return m;
}

void placePrimitives(const DistanceEngine::Impl& im, const GroupKinematics& fk, DistanceWorkspace::Data& d, int link) {
  const auto li = static_cast<std::size_t>(link);
  if (d.primitive_version[li] == fk.version()) return;
  d.primitive_version[li] = fk.version();
  for (std::size_t p = im.link_prim_begin[li]; p < im.link_prim_end[li]; ++p) {
    const Eigen::Isometry3d pose = fk.rootTLink(link) * im.primitives[p].link_T_shape;
    d.primitives[p].setTransform(pose);
    d.primitive_centre[p] = pose.translation();
  }
}
}  // namespace

namespace {
// Smallest key over the spheres [begin, end) of one group (8 or 4 of them), their centres in
// the link frame (Impl::lx, ly, lz) and k in that frame (inLinkFrame()).
template <class Shape>
inline double groupKey(const DistanceEngine::Impl& im, const ObstacleKernel& k, const ShapeParameters<D4>& p,
                       std::size_t begin, std::size_t end) {
  using simd::load, simd::vmin;
  const double* lx = im.lx.data();
  const double* ly = im.ly.data();
  const double* lz = im.lz.data();
  auto key = [&](std::size_t i) {
    const LocalPoint<D4> c = toObstacleFrame(k, load<D4>(lx + i), load<D4>(ly + i), load<D4>(lz + i));
    return Shape::key(c.x, c.y, c.z, p.a, p.b, p.c);
  };
  D4 m = key(begin);
  if (end - begin == kLanes) m = vmin(m, key(begin + 4));  // the same pattern at every query: predicted
  return vmin(vmin(m[0], m[1]), vmin(m[2], m[3]));
}

// The distance of one slot's spheres to one obstacle (pairDistance()), k in the slot's link
// frame (inLinkFrame()).
template <class Shape>
double slotDistance(const DistanceEngine::Impl& im, std::size_t slot, const ObstacleKernel& k) {
  const ShapeParameters<D4> p(k);
  double best = kInf;
  for (std::size_t g = im.slot_group_begin[slot]; g < im.slot_group_begin[slot + 1]; ++g) {
    const double key = groupKey<Shape>(im, k, p, im.group_begin[g], im.group_begin[g + 1]);
    best = std::min(best, Shape::distance(key, k.a, k.b, k.c) - im.group_radius[g]);
  }
  return best;
}

// Calls f(p, r) for each distinct sphere of a slot (centre p in the polytope's frame, radius r)
// with the best value so far, keeping the smallest f returns; k in the slot's link frame
// (inLinkFrame()). A group's padding repeats its last sphere: measured once.
template <class PerSphere>
double overConvexSpheres(const DistanceEngine::Impl& im, std::size_t slot, const ObstacleKernel& k, PerSphere f) {
  const double *lx = im.lx.data(), *ly = im.ly.data(), *lz = im.lz.data();
  double best = kInf;
  for (std::size_t g = im.slot_group_begin[slot]; g < im.slot_group_begin[slot + 1]; ++g) {
    const double r = im.group_radius[g];
    const std::size_t begin = im.group_begin[g], end = im.group_begin[g + 1];
    for (std::size_t i = begin; i < end; ++i) {
      if (i > begin && lx[i] == lx[i - 1] && ly[i] == ly[i - 1] && lz[i] == lz[i - 1]) continue;
      const LocalPoint<double> c = toObstacleFrame<double>(k, lx[i], ly[i], lz[i]);
      best = std::min(best, f(Eigen::Vector3d(c.x, c.y, c.z), r, best));
    }
  }
  return best;
}

// The distance of one slot's spheres to a convex polytope (an obstacle, or a fixed link's
// mesh): per sphere (centre c, radius r), the polytope's signed distance of c minus r, exact
// on both sides (ConvexPolytope::signedDistance: the nearest triangle outside, the nearest
// face plane inside), so the guarantees of the closed forms above hold unchanged. Scalar, in
// double precision: a convex obstacle has no single-precision lane. planeDistance(), a lower
// bound of signedDistance() at one dot product per face, first skips every sphere that cannot
// beat the best so far, so the search over the triangles runs for few spheres. No allocation
// and no virtual call: the polytope's arrays are read in place.
double convexSlotDistance(const DistanceEngine::Impl& im, std::size_t slot, const ObstacleKernel& k) {
  const ConvexPolytope& polytope = *k.polytope;
  return overConvexSpheres(im, slot, k, [&](const Eigen::Vector3d& p, double r, double best) {
    return polytope.planeDistance(p) - r >= best ? best : polytope.signedDistance(p) - r;
  });
}

// A lower bound of a whole slot's distance to a convex polytope: the face planes' distance of
// the sphere (centre in the root frame, radius) that encloses all of the slot's spheres. One
// plane pass for the slot, where the exact distance would search the triangles per sphere.
double convexEnclosingBound(const ObstacleKernel& k, const Eigen::Vector3d& root_centre, double radius) {
  const LocalPoint<double> c = toObstacleFrame<double>(k, root_centre.x(), root_centre.y(), root_centre.z());
  return k.polytope->planeDistance(Eigen::Vector3d(c.x, c.y, c.z)) - radius;
}

// The same for an obstacle of any shape, from the slot's pose: every double-precision pair
// distance of the sphere model is this one function, so the values agree to the bit.
double slotDistance(const DistanceEngine::Impl& im, std::size_t slot, const ObstacleKernel& obstacle,
                    const Eigen::Isometry3d& root_T_link) {
  const ObstacleKernel k = inLinkFrame(obstacle, root_T_link);
  if (k.type == ShapeType::Convex) return convexSlotDistance(im, slot, k);
  return withShape(k.type, [&](auto shape) { return slotDistance<decltype(shape)>(im, slot, k); });
}

}  // namespace

void DistanceEngine::obstacleDistances(const double* q, DistanceModel model, DistanceWorkspace& ws,
                                       DistanceReport& report) const {
  const Impl& im = *impl_;
  GroupKinematics& fk = ws.kinematics();
  fk.setConfiguration(q);
  DistanceWorkspace::Data& d = ws.data();
  const std::size_t n_obs = obstacles_.size();
  const std::size_t n_slots = link_slots_.size();
  report.obstacle_count = n_obs;
  report.pair_distance.resize(n_slots * n_obs);

  if (model == DistanceModel::Spheres) {
    const auto& ln = im.lanes;
    if (!ln.runs.empty()) {
      // Most pairs: the single-precision obstacle-lane loop, minus its error bound.
      for (std::size_t s = 0; s < n_slots; ++s) {
        const Eigen::Isometry3d& pose = fk.rootTLink(link_slots_[s]);
        lanes::SlotPose& sp = d.slot_pose[s];
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) sp.r[3 * i + j] = static_cast<float>(pose.linear()(i, j));
          sp.p[i] = static_cast<float>(pose.translation()[i]);
        }
      }
      ln.kernel(ln.sphereRuns(), ln.obstacleLanes(), d.slot_pose.data(), d.lane_out.data());
      const std::size_t n_lanes = ln.lane_obstacle.size();
      // Locals, so that the stores below cannot be taken to change them.
      const double margin = ln.margin;
      const float apart = static_cast<float>(2.0 * margin);  // above: value - margin > 0 in both precisions
      d.recheck.clear();
      for (std::size_t s = 0; s < n_slots; ++s) {
        for (const auto& run : ln.runs) {
          const float* from = d.lane_out.data() + s * n_lanes + run.lane;
          double* to = report.pair_distance.data() + s * n_obs + run.obstacle;
          for (std::size_t k = 0; k < run.count; ++k) to[k] = static_cast<double>(from[k]) - margin;  // vectorises
          unsigned near = 0;
          for (std::size_t k = 0; k < run.count; ++k) near |= from[k] <= apart ? 1u : 0u;  // so does this
          if (near == 0) continue;
          for (std::size_t k = 0; k < run.count; ++k) {
            if (from[k] <= apart) d.recheck.push_back(s * n_obs + run.obstacle + k);  // capacity reserved
          }
        }
      }
      // Contact or nearly: decided, and the depth measured, in double precision, so that
      // the collision verdict is exactly that of pairDistance().
      for (const std::size_t i : d.recheck) {
        const std::size_t s = i / n_obs;
        report.pair_distance[i] = slotDistance(im, s, im.kernels[i % n_obs], fk.rootTLink(link_slots_[s]));
      }
    }
    // The obstacles without a lane (the convex ones, and any other layoutLanes() left out), in
    // double precision.
    for (const std::size_t o : ln.unlaned) {
      for (std::size_t s = 0; s < n_slots; ++s) {
        report.pair_distance[s * n_obs + o] = slotDistance(im, s, im.kernels[o], fk.rootTLink(link_slots_[s]));
      }
    }
    // Near contact the exact model decides (DistanceEngineOptions::exact_below). A laned
    // value is at most 2 x the margin below pairDistance()'s, so every pair pairDistance()
    // refines is refined here too; one refined here alone has a sphere value above
    // exact_below in double precision, so both are positive and agree that it is free.
    if (options_.exact_below > 0.0) {
      for (std::size_t s = 0; s < n_slots; ++s) {
        double* pd = report.pair_distance.data() + s * n_obs;
        for (std::size_t o = 0; o < n_obs; ++o) {
          if (pd[o] < options_.exact_below) {
            pd[o] = exactLinkDistance(im, fk.rootTLink(link_slots_[s]), link_slots_[s], o, d);
          }
        }
      }
    }
  } else {
    for (int li : link_slots_) placePrimitives(im, fk, d, li);
    for (std::size_t s = 0; s < n_slots; ++s) {
      const auto li = static_cast<std::size_t>(link_slots_[s]);
      for (std::size_t o = 0; o < n_obs; ++o) {
        double m = kInf;
        for (std::size_t p = im.link_prim_begin[li]; p < im.link_prim_end[li]; ++p) {
          m = std::min(m, fclSignedDistance(d.primitives[p], im.obstacle_objects[o]));
        }
        report.pair_distance[s * n_obs + o] = m;
      }
    }
  }

  // The closest pair (the first of equal minima): the minimum with four independent
  // accumulators, so that the loop does not wait on one chain of comparisons, then its place.
  const double* pd = report.pair_distance.data();
  const std::size_t n_pairs = report.pair_distance.size();
  double m4[4] = {kInf, kInf, kInf, kInf};
  std::size_t i = 0;
  for (; i + 4 <= n_pairs; i += 4) {
    for (int l = 0; l < 4; ++l) m4[l] = pd[i + l] < m4[l] ? pd[i + l] : m4[l];
  }
  for (; i < n_pairs; ++i) m4[0] = pd[i] < m4[0] ? pd[i] : m4[0];
  const double best = std::min(std::min(m4[0], m4[1]), std::min(m4[2], m4[3]));
  std::size_t at = 0;
  while (at < n_pairs && !(pd[at] < kInf && pd[at] == best)) ++at;  // n_pairs: no finite pair
  report.min_distance = best;
  report.closest_link_slot = LinkSlot{at < n_pairs ? static_cast<int>(at / n_obs) : -1};
  report.closest_obstacle = at < n_pairs ? static_cast<int>(at % n_obs) : -1;
  report.in_collision = report.min_distance <= 0.0;
}

namespace {
// True when primitive `other`'s bounding sphere lies beyond a face plane of primitive `convex`
// (a convex piece; false for any other shape): then the two cannot touch.
bool apartByPlanes(const DistanceEngine::Impl& im, const DistanceWorkspace::Data& d, std::size_t convex, std::size_t other) {
  const ConvexPolytope* polytope = im.primitives[convex].polytope;
  if (polytope == nullptr) return false;
  const fcl::Transform3d& pose = d.primitives[convex].getTransform();
  const Eigen::Vector3d local = pose.linear().transpose() * (d.primitive_centre[other] - pose.translation());
  return polytope->planeDistance(local) > im.primitives[other].bounding_radius;
}
}  // namespace

namespace {
// The exact verdict on one self pair (links a, b) at the kinematics' configuration: each pair
// of their primitives whose bounding spheres meet, FCL's collision check. Places the moving
// links' primitives (once per configuration).
bool exactSelfContact(const DistanceEngine::Impl& im, const JointGroup& group, const GroupKinematics& fk,
                      DistanceWorkspace::Data& d, int a, int b) {
  if (group.moves(a)) placePrimitives(im, fk, d, a);  // links that do not move stay where the workspace put them
  if (group.moves(b)) placePrimitives(im, fk, d, b);
  for (std::size_t pa = im.link_prim_begin[static_cast<std::size_t>(a)]; pa < im.link_prim_end[static_cast<std::size_t>(a)]; ++pa) {
    for (std::size_t pb = im.link_prim_begin[static_cast<std::size_t>(b)]; pb < im.link_prim_end[static_cast<std::size_t>(b)]; ++pb) {
      const double reach = im.primitives[pa].bounding_radius + im.primitives[pb].bounding_radius;
      if ((d.primitive_centre[pa] - d.primitive_centre[pb]).squaredNorm() > reach * reach) continue;
      // A convex piece (the torso's trunk reaches 0.6 m from its origin, so its bounding sphere
      // screens little): the other primitive's bounding sphere against its face planes first.
      if (apartByPlanes(im, d, pa, pb) || apartByPlanes(im, d, pb, pa)) continue;
      if (fclCollide(d.primitives[pa], d.primitives[pb])) return true;
    }
  }
  return false;
}

// The exact model's lower bound on one self pair's distance: per primitive pair the distance
// of their bounding spheres when positive, else FCL's signed distance (<= 0: contact, exact).
double exactSelfBound(const DistanceEngine::Impl& im, const JointGroup& group, const GroupKinematics& fk,
                      DistanceWorkspace::Data& d, int a, int b) {
  if (group.moves(a)) placePrimitives(im, fk, d, a);
  if (group.moves(b)) placePrimitives(im, fk, d, b);
  double bound = kInf;
  for (std::size_t pa = im.link_prim_begin[static_cast<std::size_t>(a)]; pa < im.link_prim_end[static_cast<std::size_t>(a)]; ++pa) {
    for (std::size_t pb = im.link_prim_begin[static_cast<std::size_t>(b)]; pb < im.link_prim_end[static_cast<std::size_t>(b)]; ++pb) {
      const Eigen::Vector3d gap = d.primitive_centre[pb] - d.primitive_centre[pa];
      const double spheres = sd::sphereTo<sd::Sphere<>>(gap.x(), gap.y(), gap.z(), im.primitives[pb].bounding_radius,
                                                        im.primitives[pa].bounding_radius, 0.0, 0.0);
      bound = std::min(bound, spheres > 0.0 ? spheres : fclSignedDistance(d.primitives[pa], d.primitives[pb]));
    }
  }
  return bound;
}
}  // namespace

void DistanceEngine::placeTreeCentres(DistanceWorkspace& ws) const {
  const GroupKinematics& fk = ws.kinematics();
  DistanceWorkspace::Data& d = ws.data();
  if (d.tree_version == fk.version()) return;
  for (std::size_t s = 0; s < link_slots_.size(); ++s) {
    d.tree_centre[s] = fk.rootTLink(link_slots_[s]) * impl_->slot_trees[s].centre();
    d.tree_x[s] = d.tree_centre[s].x(), d.tree_y[s] = d.tree_centre[s].y(), d.tree_z[s] = d.tree_centre[s].z();
  }
  d.tree_version = fk.version();
}

double DistanceEngine::selfSphereBound(std::size_t pair, DistanceWorkspace& ws, double need) const {
  placeTreeCentres(ws);
  return selfSphereBoundAt(pair, ws.kinematics().rootTLinks().data(), ws.data().tree_centre.data(), ws, need);
}

double DistanceEngine::selfSphereBoundAt(std::size_t pair, const Eigen::Isometry3d* root_T_link, const Eigen::Vector3d* tree_centre,
                                         DistanceWorkspace& ws, double need) const {
  const Impl& im = *impl_;
  DistanceWorkspace::Data& d = ws.data();
  const auto [sa, sb] = self_pair_slots_[pair];
  if (sa >= 0 && sb >= 0) {
    // Both links move: their roots' spheres, then the trees in link b's frame.
    const auto a = static_cast<std::size_t>(sa), b = static_cast<std::size_t>(sb);
    if (im.slot_trees[a].empty() || im.slot_trees[b].empty()) return -kInf;  // no spheres, no bound
    const double whole = (tree_centre[a] - tree_centre[b]).norm() - im.slot_trees[a].radius() - im.slot_trees[b].radius();
    if (whole > need) return whole;
    const Eigen::Isometry3d b_T_a = root_T_link[link_slots_[b]].inverse(Eigen::Isometry) * root_T_link[link_slots_[a]];
    return internal::treeTreeBound(im.slot_trees[a], internal::Placement::of(b_T_a), im.slot_trees[b], need, d.traversal);
  }
  const int slot = im.fixed_slot[pair];
  if (slot < 0) return -kInf;  // neither link is a slot: no sphere model, the exact one decides
  // One link fixed: the moving tree against the box round the fixed link, then against each of
  // its primitives (their boxes, then their exact shapes).
  const auto s = static_cast<std::size_t>(slot);
  const internal::SphereTree& tree = im.slot_trees[s];
  if (tree.empty()) return -kInf;
  const double whole = internal::sphereToBox(tree_centre[s], tree.radius(), im.fixed_lower[pair], im.fixed_upper[pair]);
  if (whole > need) return whole;
  double bound = kInf;
  for (std::size_t k = im.fixed_begin[pair]; k < im.fixed_begin[pair + 1]; ++k) {
    bound = std::min(bound, internal::treeShapeBound(tree, root_T_link[link_slots_[s]], tree_centre[s],
                                                     im.fixed_primitives[k], need, d.traversal));
    if (bound <= 0.0) break;
  }
  return bound;
}

namespace {
// [m] The sphere trees' bounds, taken in double precision from each sphere's own radius, may
// exceed pairDistance()'s sphere loop (whose groups round radii equal to 1e-12 m up) by that
// much: bounds of that loop's values subtract this.
constexpr double kTreeSlack = 1e-9;

// The one formula of the screens' box tests: the squared distance from the point (cx, cy, cz)
// to the axis-aligned box [l, u] (0 inside it), lane-wise for V = D4 (boxes or points in the
// lanes) and for V = double.
template <class V>
V squaredGapToBox(V cx, V cy, V cz, V lx, V ly, V lz, V ux, V uy, V uz) {
  using simd::vmax;
  const V ox = vmax(vmax(lx - cx, cx - ux), V{});
  const V oy = vmax(vmax(ly - cy, cy - uy), V{});
  const V oz = vmax(vmax(lz - cz, cz - uz), V{});
  return ox * ox + oy * oy + oz * oz;
}

// The squared distances from the point c (root frame) to the boxes round obstacles o .. o + 3
// (padding lanes: far away).
D4 squaredGapsToBoxes(const DistanceEngine::Impl& im, std::size_t o, const Eigen::Vector3d& c) {
  using simd::load, simd::splat;
  return squaredGapToBox(splat<D4>(c.x()), splat<D4>(c.y()), splat<D4>(c.z()), load<D4>(im.obstacle_lx.data() + o),
                         load<D4>(im.obstacle_ly.data() + o), load<D4>(im.obstacle_lz.data() + o),
                         load<D4>(im.obstacle_ux.data() + o), load<D4>(im.obstacle_uy.data() + o),
                         load<D4>(im.obstacle_uz.data() + o));
}
}  // namespace

void DistanceEngine::obstacleScreenBounds(const double* q, DistanceWorkspace& ws, double* out) const {
  using simd::load, simd::splat, simd::store, simd::vmax, simd::vsqrt;
  const Impl& im = *impl_;
  GroupKinematics& fk = ws.kinematics();
  fk.setConfiguration(q);
  placeTreeCentres(ws);
  const DistanceWorkspace::Data& d = ws.data();
  const std::size_t n_obs = obstacles_.size();
  const std::size_t padded = im.obstacle_lx.size();
  for (std::size_t s = 0; s < link_slots_.size(); ++s) {
    const internal::SphereTree& tree = im.slot_trees[s];
    double* row = out + s * n_obs;
    if (tree.empty()) {
      std::fill(row, row + n_obs, -kInf);
      continue;
    }
    const D4 r = splat<D4>(tree.radius() + kTreeSlack);
    for (std::size_t o = 0; o < padded; o += 4) {
      const D4 bound = vsqrt(squaredGapsToBoxes(im, o, d.tree_centre[s])) - r;
      for (std::size_t k = 0; k < 4 && o + k < n_obs; ++k) row[o + k] = bound[k];
    }
  }
}

double DistanceEngine::obstaclePairBound(const double* q, std::size_t slot, std::size_t obstacle, DistanceWorkspace& ws,
                                         double need) const {
  const Impl& im = *impl_;
  GroupKinematics& fk = ws.kinematics();
  fk.setConfiguration(q);
  placeTreeCentres(ws);
  const internal::SphereTree& tree = im.slot_trees[slot];
  if (!tree.empty()) {
    const double bound = internal::treeShapeBound(tree, fk.rootTLink(link_slots_[slot]), ws.data().tree_centre[slot],
                                                  im.obstacle_primitives[obstacle], std::max(need, 0.0) + kTreeSlack,
                                                  ws.data().traversal) - kTreeSlack;
    if (bound > 0.0) return bound;
  }
  return pairDistanceAt(fk.rootTLink(link_slots_[slot]), slot, obstacle, DistanceModel::Spheres, ws);
}

bool DistanceEngine::provesObstaclesApart(const double* q, DistanceWorkspace& ws) const {
  ws.kinematics().setConfiguration(q);
  placeTreeCentres(ws);
  return obstaclesApartAt(ws.kinematics(), ws.data().tree_centre.data(), ws);
}

bool DistanceEngine::obstaclesApartAt(const GroupKinematics& fk, const Eigen::Vector3d* tree_centre,
                                      DistanceWorkspace& ws) const {
  using simd::splat;
  const Impl& im = *impl_;
  DistanceWorkspace::Data& d = ws.data();
  const std::size_t padded = im.obstacle_lx.size();
  constexpr double kProof = kTreeSlack;  // below it, no proof of the sphere loop's sign
  for (std::size_t s = 0; s < link_slots_.size(); ++s) {
    const internal::SphereTree& tree = im.slot_trees[s];
    if (tree.empty()) return false;
    // The tree's root sphere against the boxes round four obstacles at a time: a squared
    // distance beyond the radius settles the pair.
    const Eigen::Vector3d& c = tree_centre[s];
    const D4 reach2 = splat<D4>(tree.radius() * tree.radius());
    for (std::size_t o = 0; o < padded; o += 4) {
      const D4 d2 = squaredGapsToBoxes(im, o, c);
      for (std::size_t k = 0; k < 4; ++k) {
        if (d2[k] > reach2[k]) continue;  // padding lanes are always beyond
        const double bound = internal::treeShapeBound(tree, fk.rootTLink(link_slots_[s]), c, im.obstacle_primitives[o + k],
                                                      kProof, d.traversal);
        if (!(bound > kProof)) return false;
      }
    }
  }
  return true;
}

namespace {
// Calls visit(p) in increasing p for every byte flags[p] with a bit of `bits` set (flags padded
// with zeros to whole 8-byte words), skipping a word of eight clear bytes at a time (most
// pairs are settled by the screen); stops, returning false, at the first visit that does.
template <class Visit>
bool forEachFlagged(const std::vector<std::uint8_t>& flags, std::uint8_t bits, Visit visit) {
  const std::uint64_t word_bits = 0x0101010101010101ULL * bits;
  for (std::size_t w = 0; w < flags.size(); w += 8) {
    std::uint64_t word;
    std::memcpy(&word, flags.data() + w, sizeof word);
    if ((word & word_bits) == 0) continue;
    for (std::size_t p = w; p < w + 8; ++p) {
      if ((flags[p] & bits) && !visit(p)) return false;
    }
  }
  return true;
}

// The first screen of the self checks with four states in the lanes (selfCollisions()): for
// every self pair with spheres, emit(pair, d2, reach) with d2 the squared distances between the
// centres of the spheres round its links' trees (or from the tree's centre to the box round a
// fixed link), the centres x[4 slot + lane] (DistanceEngine::kStateLanes), and reach the radii
// that must fit in it; plain loops over the structure of arrays, every array through a local
// pointer (stores through the caller's output could otherwise be taken to change the vectors'
// own pointers). One state has its own loop, the slots in the lanes (screenSlotsInLanes()).
// The four lanes of slot `slot`'s centre coordinate x (x[4 slot + lane]).
D4 centreOf(const double* x, std::uint32_t slot) { return simd::load<D4>(x + std::size_t{slot} * 4); }

template <class Emit>
void screenPairs(const DistanceEngine::Impl& im, const double* x, const double* y, const double* z, Emit emit) {
  using simd::splat;
  const auto& sc = im.screen;
  {
    const std::uint32_t* a = sc.a.data();
    const std::uint32_t* b = sc.b.data();
    const std::uint32_t* pair = sc.pair.data();
    const double* reach = sc.reach.data();
    const std::size_t n = sc.pair.size();
    for (std::size_t i = 0; i < n; ++i) {
      const D4 dx = centreOf(x, a[i]) - centreOf(x, b[i]);
      const D4 dy = centreOf(y, a[i]) - centreOf(y, b[i]);
      const D4 dz = centreOf(z, a[i]) - centreOf(z, b[i]);
      emit(pair[i], dx * dx + dy * dy + dz * dz, reach[i]);
    }
  }
  {
    const std::uint32_t* slot = sc.fixed_slot.data();
    const std::uint32_t* pair = sc.fixed_pair.data();
    const double *lx = sc.lx.data(), *ly = sc.ly.data(), *lz = sc.lz.data();
    const double *ux = sc.ux.data(), *uy = sc.uy.data(), *uz = sc.uz.data();
    const double* reach = sc.fixed_reach.data();
    const std::size_t n = sc.fixed_pair.size();
    for (std::size_t i = 0; i < n; ++i) {
      emit(pair[i],
           squaredGapToBox(centreOf(x, slot[i]), centreOf(y, slot[i]), centreOf(z, slot[i]), splat<D4>(lx[i]),
                           splat<D4>(ly[i]), splat<D4>(lz[i]), splat<D4>(ux[i]), splat<D4>(uy[i]), splat<D4>(uz[i])),
           reach[i]);
    }
  }
}

// The single-state screen, the slots in the lanes: every place of SelfScreen's matrix that can
// hold a pair, four at a time, chunk(d2, at) with d2 the squared distances (between two slots'
// tree centres, or from a slot's tree centre to a fixed link's box) of the places at .. at + 3.
// Contiguous loads, no gather; the centres x, y, z padded to SelfScreen::columns.
template <class Chunk>
void screenSlotsInLanes(const DistanceEngine::Impl& im, std::size_t n_slots, const double* x, const double* y,
                        const double* z, Chunk chunk) {
  using simd::load, simd::splat;
  const auto& sc = im.screen;
  const std::size_t m = sc.columns;
  for (std::size_t a = 0; a + 1 < n_slots; ++a) {
    const D4 ax = splat<D4>(x[a]), ay = splat<D4>(y[a]), az = splat<D4>(z[a]);
    for (std::size_t c = (a + 1) / 4 * 4; c < m; c += 4) {
      const D4 dx = ax - load<D4>(x + c), dy = ay - load<D4>(y + c), dz = az - load<D4>(z + c);
      chunk(dx * dx + dy * dy + dz * dz, a * m + c);
    }
  }
  for (std::size_t f = 0; f < sc.box_lower.size(); ++f) {
    const Eigen::Vector3d &lo = sc.box_lower[f], &hi = sc.box_upper[f];
    const D4 lx = splat<D4>(lo.x()), ly = splat<D4>(lo.y()), lz = splat<D4>(lo.z());
    const D4 ux = splat<D4>(hi.x()), uy = splat<D4>(hi.y()), uz = splat<D4>(hi.z());
    for (std::size_t c = 0; c < m; c += 4) {
      chunk(squaredGapToBox(load<D4>(x + c), load<D4>(y + c), load<D4>(z + c), lx, ly, lz, ux, uy, uz),
            (n_slots + f) * m + c);
    }
  }
}
}  // namespace

template <class OnContact>
void DistanceEngine::forEachSelfContact(const double* q, DistanceWorkspace& ws, OnContact on_contact) const {
  ensureSelfPairTables();
  const Impl& im = *impl_;
  GroupKinematics& fk = ws.kinematics();
  fk.setConfiguration(q);
  DistanceWorkspace::Data& d = ws.data();
  placeTreeCentres(ws);
  // First screen: the spheres round the links' trees (and the boxes round fixed links), the
  // slots in the lanes; then the pairs left, in pair order (so that the first contact reported
  // is the first pair's): the spheres' trees, and where the spheres touch, FCL on the real
  // geometry. One pair at a time, the screen's gathers and flag stores had been most of it
  // under perf.
  const auto& sc = im.screen;
  std::uint32_t* near = d.near_list.data();
  std::size_t n = 0;
  for (const std::uint32_t p : sc.other_pair) near[n++] = p;
  const double* reach2 = sc.lane_reach2.data();
  const std::uint32_t* pair = sc.lane_pair.data();
  screenSlotsInLanes(im, link_slots_.size(), d.tree_x.data(), d.tree_y.data(), d.tree_z.data(), [&](D4 d2, std::size_t at) {
    for (unsigned mask = simd::lessEqualMask(d2, simd::load<D4>(reach2 + at)); mask != 0; mask &= mask - 1) {
      near[n++] = pair[at + static_cast<std::size_t>(__builtin_ctz(mask))];
    }
  });
  std::sort(near, near + n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t p = near[k];
    if (im.tabulated(p, q) > 0.0 || selfSphereBound(p, ws, 0.0) > 0.0) continue;
    const auto [a, b] = self_pairs_[p];
    if (exactSelfContact(im, group_, fk, d, a, b) && !on_contact(a, b)) return;
  }
}

double DistanceEngine::selfPairDistanceBound(const double* q, std::size_t pair, DistanceWorkspace& ws,
                                             double need) const {
  ensureSelfPairTables();
  if (const double tabulated = impl_->tabulated(pair, q); tabulated > std::max(need, 0.0)) return tabulated;
  GroupKinematics& fk = ws.kinematics();
  fk.setConfiguration(q);
  const double bound = selfSphereBound(pair, ws, std::max(need, 0.0));
  if (bound > 0.0) return bound;
  const auto [a, b] = self_pairs_[pair];
  return exactSelfBound(*impl_, group_, fk, ws.data(), a, b);
}

void DistanceEngine::selfPairScreenBounds(const double* q, DistanceWorkspace& ws, double* out) const {
  ensureSelfPairTables();
  screenSelfPairs(q, ws, out);
  const Impl& im = *impl_;
  for (const std::uint32_t p : im.tabulated_pairs) out[p] = std::max(out[p], im.tabulated(p, q));
}

void DistanceEngine::screenSelfPairs(const double* q, DistanceWorkspace& ws, double* out) const {
  const Impl& im = *impl_;
  ws.kinematics().setConfiguration(q);
  placeTreeCentres(ws);
  for (const std::uint32_t p : im.screen.other_pair) out[p] = -kInf;
  DistanceWorkspace::Data& d = ws.data();
  // The square roots four at a time in the screen's places, then each into its pair's place
  // (one pair at a time, the screen had been a fifth of bench_planner's segment_self_collision
  // under perf).
  double* gap = d.screen_gap.data();
  const double* reach = im.screen.lane_reach.data();
  screenSlotsInLanes(im, link_slots_.size(), d.tree_x.data(), d.tree_y.data(), d.tree_z.data(), [&](D4 d2, std::size_t at) {
    simd::store(gap + at, simd::vsqrt(d2) - simd::load<D4>(reach + at));
  });
  for (const auto& [p, at] : im.screen.pair_at) out[p] = gap[at];
}

bool DistanceEngine::selfPairTableProvesApart(std::size_t pair, const double* qa, const double* qb) const {
  ensureSelfPairTables();
  const std::int32_t t = impl_->table_of_pair[pair];
  return t >= 0 && impl_->pair_tables[static_cast<std::size_t>(t)].provesApart(qa, qb);
}

bool DistanceEngine::selfPairTabulated(std::size_t pair) const {
  ensureSelfPairTables();
  return impl_->table_of_pair.at(pair) >= 0;
}

double DistanceEngine::selfPairMotionBound(std::size_t pair, const double* qa, const double* qb) const {
  const std::size_t dof = group_.dof();
  return safeplan::motionBound(self_pair_motion_coefficients_.data() + pair * dof, qa, qb, dof);
}

void DistanceEngine::selfPairMotionBounds(const double* qa, const double* qb, double* out) const {
  const std::size_t dof = group_.dof(), n = self_pairs_.size();
  const double* column = impl_->pair_motion_columns.data();
  std::fill(out, out + n, 0.0);
  // The terms in joint order, as motionBound() adds them.
  for (std::size_t j = 0; j < dof; ++j, column += n) {
    const double dq = std::abs(qb[j] - qa[j]);
    for (std::size_t p = 0; p < n; ++p) out[p] += column[p] * dq;
  }
}

bool DistanceEngine::selfCollision(const double* q, DistanceWorkspace& ws, std::pair<int, int>* colliding_pair) const {
  std::pair<int, int> first{-1, -1};
  forEachSelfContact(q, ws, [&](int a, int b) {
    first = {a, b};
    return false;  // the first contact decides
  });
  if (colliding_pair) *colliding_pair = first;
  return first.first >= 0;
}

std::vector<std::pair<int, int>> DistanceEngine::selfCollidingPairs(const double* q, DistanceWorkspace& ws) const {
  std::vector<std::pair<int, int>> pairs;
  forEachSelfContact(q, ws, [&](int a, int b) {
    pairs.emplace_back(a, b);
    return true;
  });
  return pairs;
}

void DistanceEngine::placeStateLanes(const double* qs, std::size_t first, std::size_t count, DistanceWorkspace& ws) const {
  const Impl& im = *impl_;
  DistanceWorkspace::Data& d = ws.data();
  const std::size_t dof = group_.dof(), n_slots = link_slots_.size();
  for (std::size_t l = 0; l < count; ++l) {
    GroupKinematics& fk = d.lane_fk[l];
    fk.setConfiguration(qs + (first + l) * dof);
    if (d.lane_version[l] == fk.version()) continue;  // this lane's centres are those already
    Eigen::Vector3d* centre = d.lane_centre.data() + l * n_slots;
    for (std::size_t s = 0; s < n_slots; ++s) {
      centre[s] = fk.rootTLink(link_slots_[s]) * im.slot_trees[s].centre();
      d.lane_x[s * kStateLanes + l] = centre[s].x();
      d.lane_y[s * kStateLanes + l] = centre[s].y();
      d.lane_z[s * kStateLanes + l] = centre[s].z();
    }
    d.lane_version[l] = fk.version();
  }
  // Spare lanes repeat the last state, so that every lane holds a real configuration's values.
  for (std::size_t l = count; l < kStateLanes; ++l) {
    for (std::size_t s = 0; s < n_slots; ++s) {
      d.lane_x[s * kStateLanes + l] = d.lane_x[s * kStateLanes + count - 1];
      d.lane_y[s * kStateLanes + l] = d.lane_y[s * kStateLanes + count - 1];
      d.lane_z[s * kStateLanes + l] = d.lane_z[s * kStateLanes + count - 1];
    }
  }
}

void DistanceEngine::selfCollisions(const double* qs, std::size_t count, DistanceWorkspace& ws,
                                    std::uint8_t* has_contact) const {
  static_assert(kStateLanes == 4, "the lanes are one D4");
  ensureSelfPairTables();
  const Impl& im = *impl_;
  DistanceWorkspace::Data& d = ws.data();
  const std::size_t dof = group_.dof(), n_slots = link_slots_.size();
  const auto& sc = im.screen;
  for (std::size_t first = 0; first < count; first += kStateLanes) {
    const std::size_t lanes = std::min(kStateLanes, count - first);
    placeStateLanes(qs, first, lanes, ws);
    // The screen of forEachSelfContact() with the states in the lanes: per pair, the bits of
    // the lanes it leaves unsettled.
    std::uint8_t* near = d.near_lanes.data();
    for (const std::uint32_t p : sc.other_pair) near[p] = 0xf;
    screenPairs(im, d.lane_x.data(), d.lane_y.data(), d.lane_z.data(), [near](std::uint32_t p, D4 d2, double reach) {
      near[p] = static_cast<std::uint8_t>(simd::lessEqualMask(d2, simd::splat<D4>(reach * reach)));
    });
    // Each lane's unsettled pairs in pair order, as forEachSelfContact() takes them.
    for (std::size_t l = 0; l < lanes; ++l) {
      const double* q = qs + (first + l) * dof;
      const GroupKinematics& lane_fk = d.lane_fk[l];
      const Eigen::Vector3d* centre = d.lane_centre.data() + l * n_slots;
      const bool free = forEachFlagged(d.near_lanes, static_cast<std::uint8_t>(1u << l), [&](std::size_t p) {
        if (im.tabulated(p, q) > 0.0 || selfSphereBoundAt(p, lane_fk.rootTLinks().data(), centre, ws, 0.0) > 0.0) return true;
        // The exact verdict in the workspace's own kinematics, which its placed primitives
        // follow (a spheres' contact is rare in a free state).
        GroupKinematics& fk = ws.kinematics();
        fk.setConfiguration(q);
        const auto [la, lb] = self_pairs_[p];
        return !exactSelfContact(im, group_, fk, d, la, lb);
      });
      has_contact[first + l] = free ? 0 : 1;
    }
  }
}

void DistanceEngine::provesObstaclesApart(const double* qs, std::size_t count, DistanceWorkspace& ws,
                                          std::uint8_t* apart) const {
  using simd::load, simd::splat, simd::lessEqualMask;
  const Impl& im = *impl_;
  DistanceWorkspace::Data& d = ws.data();
  const std::size_t n_slots = link_slots_.size();
  const std::size_t n_obs = obstacles_.size();
  for (std::size_t first = 0; first < count; first += kStateLanes) {
    const std::size_t lanes = std::min(kStateLanes, count - first);
    placeStateLanes(qs, first, lanes, ws);
    unsigned open = (1u << lanes) - 1;  // the lanes not disproven yet
    // Each slot's root sphere against each obstacle's box, the four states in the lanes; a
    // lane whose sphere reaches the box is settled for that state alone, as the single-state
    // call settles it (the tree against the exact shape).
    for (std::size_t s = 0; s < n_slots && open; ++s) {
      const internal::SphereTree& tree = im.slot_trees[s];
      if (tree.empty()) {
        open = 0;
        break;
      }
      const D4 cx = load<D4>(d.lane_x.data() + s * kStateLanes);
      const D4 cy = load<D4>(d.lane_y.data() + s * kStateLanes);
      const D4 cz = load<D4>(d.lane_z.data() + s * kStateLanes);
      const D4 reach2 = splat<D4>(tree.radius() * tree.radius());
      for (std::size_t o = 0; o < n_obs && open; ++o) {
        const D4 gap2 = squaredGapToBox(cx, cy, cz, splat<D4>(im.obstacle_lx[o]), splat<D4>(im.obstacle_ly[o]),
                                        splat<D4>(im.obstacle_lz[o]), splat<D4>(im.obstacle_ux[o]),
                                        splat<D4>(im.obstacle_uy[o]), splat<D4>(im.obstacle_uz[o]));
        unsigned reach = lessEqualMask(gap2, reach2) & open;
        while (reach) {
          const unsigned l = static_cast<unsigned>(__builtin_ctz(reach));
          reach &= reach - 1;
          const double bound = internal::treeShapeBound(tree, d.lane_fk[l].rootTLink(link_slots_[s]),
                                                        d.lane_centre[l * n_slots + s], im.obstacle_primitives[o],
                                                        kTreeSlack, d.traversal);
          if (!(bound > kTreeSlack)) open &= ~(1u << l);
        }
      }
    }
    for (std::size_t l = 0; l < lanes; ++l) apart[first + l] = (open >> l) & 1u;
  }
}

double DistanceEngine::pairDistance(const double* q, std::size_t slot, std::size_t obstacle, DistanceModel model,
                                    DistanceWorkspace& ws) const {
  GroupKinematics& fk = ws.kinematics();
  fk.setConfiguration(q);
  return pairDistanceAt(fk.rootTLink(link_slots_[slot]), slot, obstacle, model, ws);
}

double DistanceEngine::pairDistanceAt(const Eigen::Isometry3d& root_T_link, std::size_t slot, std::size_t obstacle,
                                      DistanceModel model, DistanceWorkspace& ws) const {
  const Impl& im = *impl_;
  DistanceWorkspace::Data& d = ws.data();
  if (model == DistanceModel::Spheres) {
    const double spheres = slotDistance(im, slot, im.kernels[obstacle], root_T_link);
    if (options_.exact_below == 0.0 || spheres >= options_.exact_below) return spheres;
  }
  return exactLinkDistance(im, root_T_link, link_slots_[slot], obstacle, d);
}

void DistanceEngine::obstacleDistanceBounds(const double* q, DistanceWorkspace& ws, std::vector<double>& out) const {
  const Impl& im = *impl_;
  ws.kinematics().setConfiguration(q);
  placeTreeCentres(ws);  // the sphere enclosing a slot's spheres: its tree's root
  const std::size_t n_obs = obstacles_.size();
  out.resize(link_slots_.size() * n_obs);
  for (std::size_t s = 0; s < link_slots_.size(); ++s) {
    const Eigen::Vector3d& c = ws.data().tree_centre[s];
    const double radius = im.slot_trees[s].radius();
    if (im.slot_trees[s].empty()) {
      std::fill(out.begin() + static_cast<std::ptrdiff_t>(s * n_obs), out.begin() + static_cast<std::ptrdiff_t>((s + 1) * n_obs), -kInf);
      continue;
    }
    for (std::size_t o = 0; o < n_obs; ++o) {
      const ObstacleKernel& k = im.kernels[o];
      if (k.type == ShapeType::Convex) {  // these bounds are meant to be cheap: the face planes'
        out[s * n_obs + o] = convexEnclosingBound(k, c, radius);
        continue;
      }
      const LocalPoint<double> p = toObstacleFrame<double>(k, c.x(), c.y(), c.z());
      out[s * n_obs + o] = withShape(k.type, [&](auto shape) {
        return sd::sphereTo<decltype(shape)>(p.x, p.y, p.z, radius, k.a, k.b, k.c);
      });
    }
  }
}

double DistanceEngine::motionBound(std::size_t slot, const double* qa, const double* qb) const {
  const std::size_t dof = group_.dof();
  return safeplan::motionBound(motion_coefficients_.data() + slot * dof, qa, qb, dof);
}

void DistanceEngine::axisDistances(const double* q, DistanceWorkspace& ws, double* out) const {
  DistanceWorkspace::Data& d = ws.data();
  axisFrame(q, ws, d.axes.data(), d.tree_centre.data());
  for (std::size_t s = 0; s < link_slots_.size(); ++s) axisRow(s, d.axes.data(), d.tree_centre.data(), out + s * group_.dof());
}

void DistanceEngine::axisFrame(const double* q, DistanceWorkspace& ws, JointAxis* axes, Eigen::Vector3d* centres) const {
  GroupKinematics& fk = ws.kinematics();
  fk.setConfiguration(q);
  placeTreeCentres(ws);
  jointAxes(fk, axes);
  const DistanceWorkspace::Data& d = ws.data();
  if (centres != d.tree_centre.data()) std::copy(d.tree_centre.begin(), d.tree_centre.end(), centres);
}

void DistanceEngine::axisRow(std::size_t slot, const JointAxis* axes, const Eigen::Vector3d* centres, double* row) const {
  const std::size_t dof = group_.dof();
  const double* coefficients = motion_coefficients_.data() + slot * dof;
  const internal::SphereTree& tree = impl_->slot_trees[slot];
  if (tree.empty()) {
    std::copy(coefficients, coefficients + dof, row);
    return;
  }
  // The tree's root sphere encloses all of the slot's spheres. The max over its four entries
  // measured no tighter (median 0.738 x lambda against 0.725 in the MotionBound test: a
  // child's sphere need not lie in its parent's) and 1.2 x slower on bench_planner's
  // segment_self_collision.
  const Eigen::Vector3d& centre = centres[slot];
  const double radius = tree.radius();
  for (std::size_t j = 0; j < dof; ++j) row[j] = lever(axes[j], centre, radius, coefficients[j]);
}

SegmentTravel DistanceEngine::slotTravel(std::size_t slot, const double* qa, const double* qb, const double* axis_a,
                                         const double* axis_b) const {
  const std::size_t dof = group_.dof();
  const double* ra = axis_a + slot * dof;
  const double* rb = axis_b + slot * dof;
  return segmentTravel(
      motion_coefficients_.data() + slot * dof, [ra](std::size_t j) { return ra[j]; },
      [rb](std::size_t j) { return rb[j]; }, impl_->joint_tree, qa, qb, dof);
}

SegmentTravel DistanceEngine::selfPairTravel(std::size_t pair, const double* qa, const double* qb,
                                             const double* axis_a, const double* axis_b) const {
  const std::size_t dof = group_.dof();
  const int* slot_of = impl_->pair_joint_slot.data() + pair * dof;
  // Where no slot is named the coefficient is 0 and segmentTravel() reads nothing.
  auto at = [slot_of, dof](const double* table) {
    return [table, slot_of, dof](std::size_t j) { return table[static_cast<std::size_t>(slot_of[j]) * dof + j]; };
  };
  return segmentTravel(self_pair_motion_coefficients_.data() + pair * dof, at(axis_a), at(axis_b), impl_->joint_tree,
                       qa, qb, dof);
}

void DistanceEngine::evaluate(const double* q, DistanceModel model, DistanceWorkspace& ws, DistanceReport& report) const {
  obstacleDistances(q, model, ws, report);
  report.self_collision = selfCollision(q, ws, &report.self_collision_pair);
}

}  // namespace safeplan
