// Google Benchmark programs for the hot path of the planner: forward kinematics of
// Baxter's 7-joint right arm, and link-obstacle distances with the sphere model and with
// exact FCL distances on the same geometry (20 random boxes); the same for both arms as one
// 14-joint group (issue 12: the 20 boxes and their mirror images, so that each arm has the
// right arm's scene); segment clearance on the balloons scenario; moving 24 obstacles with
// setObstaclePoses() against a new engine.
//
// Every benchmark iteration is one configuration, taken in turn from a pre-generated ring
// of random configurations within the joint limits, so "Time" is the time per
// configuration. At the end of the run the custom reporter prints the ratio
// exact/spheres from the measurements of this same run.
//
//   bench_distance [--benchmark_min_time=2] [--benchmark_repetitions=5] ...
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <ostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/safety/clearance.hpp"
#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/geometry/obstacle.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/model/self_collision.hpp"
#include "safeplan/geometry/shapes.hpp"

namespace {

using namespace safeplan;

constexpr std::size_t kRing = 1024;  // power of two: index with a mask
constexpr int kBoxes = 20;
constexpr std::uint64_t kConfigSeed = 0x5afe0001ULL;
constexpr std::uint64_t kBoxSeed = 0x5afe0002ULL;

const char* const kFkName = "BM_ForwardKinematics/right_arm";
const char* const kSpheresName = "BM_ObstacleDistances/spheres";
const char* const kExactName = "BM_ObstacleDistances/exact";
const char* const kSpheresPortableName = "BM_ObstacleDistances/spheres_portable_loop";
const char* const kFkBothName = "BM_ForwardKinematics/both_arms";
const char* const kSpheresBothName = "BM_ObstacleDistances/both_arms_spheres";
const char* const kExactBothName = "BM_ObstacleDistances/both_arms_exact";
const char* const kClearanceSpheresName = "BM_SegmentClearance/spheres";
const char* const kClearanceExactName = "BM_SegmentClearance/exact";
const char* const kClearanceExactAllName = "BM_SegmentClearance/exact_every_pair";
const char* const kClearanceSpheresAllName = "BM_SegmentClearance/spheres_every_pair";

// 20 boxes: edges 0.05-0.3 m, centres in x [0, 1.2], y [-1.2, 0.4], z [-0.4, 1.0] (the
// region the right arm reaches), uniformly random orientations.
std::vector<Obstacle> randomBoxes() {
  std::mt19937_64 rng(kBoxSeed);
  std::uniform_real_distribution<double> edge(0.05, 0.3), x(0.0, 1.2), y(-1.2, 0.4), z(-0.4, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Obstacle> boxes;
  for (int i = 0; i < kBoxes; ++i) {
    Obstacle o;
    o.name = "box" + std::to_string(i);
    o.category = ObstacleCategory::Object;
    o.weight = defaultWeight(o.category);
    const double sx = edge(rng), sy = edge(rng), sz = edge(rng);
    o.shape = Shape::box(Eigen::Vector3d(sx, sy, sz));
    const double px = x(rng), py = y(rng), pz = z(rng);
    // A normalised 4-D Gaussian is a uniformly distributed rotation.
    const double qw = gauss(rng), qx = gauss(rng), qy = gauss(rng), qz = gauss(rng);
    o.root_T_obstacle = Eigen::Isometry3d::Identity();
    o.root_T_obstacle.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    o.root_T_obstacle.translation() = Eigen::Vector3d(px, py, pz);
    boxes.push_back(std::move(o));
  }
  return boxes;
}

// The boxes and their mirror images in the robot's plane of symmetry (y -> -y): the left
// arm's region gets the right arm's scene. A reflection M = diag(1, -1, 1) maps a pose (R, p)
// to (M R M, M p), again a rotation.
std::vector<Obstacle> mirroredBoxes() {
  std::vector<Obstacle> boxes = randomBoxes();
  const std::size_t n = boxes.size();
  const Eigen::Matrix3d m = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  for (std::size_t i = 0; i < n; ++i) {
    Obstacle o = boxes[i];
    o.name = "mirror_" + o.name;
    o.root_T_obstacle.linear() = m * boxes[i].root_T_obstacle.linear() * m;
    o.root_T_obstacle.translation() = m * boxes[i].root_T_obstacle.translation();
    boxes.push_back(std::move(o));
  }
  return boxes;
}

// A ring of kRing random configurations of `group` within its limits, row after row.
std::vector<double> randomRing(const JointGroup& group) {
  std::mt19937_64 rng(kConfigSeed);
  const std::size_t dof = group.dof();
  std::vector<double> ring(kRing * dof);
  for (std::size_t k = 0; k < kRing; ++k) {
    for (std::size_t j = 0; j < dof; ++j) {
      const auto e = static_cast<Eigen::Index>(j);
      std::uniform_real_distribution<double> u(group.lowerLimits()[e], group.upperLimits()[e]);
      ring[k * dof + j] = u(rng);
    }
  }
  return ring;
}

// Everything shared by the benchmarks, built once.
struct Setup {
  RobotModel model = RobotModel::fromUrdfFile(SAFEPLAN_SOURCE_DIR "/scenarios/robots/baxter/baxter.urdf");
  JointGroup group{model, "base", {"right_gripper"}};
  DistanceEngine engine{model, group, randomBoxes(), adjacentLinkExemptions(model)};  // tolerance 1 cm
  // Coarser coverings of the same geometry, to show what the tolerance costs.
  DistanceEngine engine_2cm{model, group, randomBoxes(), adjacentLinkExemptions(model), options(0.02)};
  DistanceEngine engine_3cm{model, group, randomBoxes(), adjacentLinkExemptions(model), options(0.03)};
  // Every primitive at 1 cm, the fingers too (the model before thin parts were covered at
  // 3 mm), to show what the thin-part tolerance costs.
  DistanceEngine engine_uniform{model, group, randomBoxes(), adjacentLinkExemptions(model), options(0.01, true, 0.01)};
  // The portable single-precision loop (what a processor without AVX-512 runs), 1 cm.
  DistanceEngine engine_portable{model, group, randomBoxes(), adjacentLinkExemptions(model), options(0.01, false)};
  static DistanceEngineOptions options(double tolerance, bool avx512 = true, double thin_part_tolerance = 0.003) {
    DistanceEngineOptions o;
    o.sphere_tolerance = tolerance;
    o.allow_avx512 = avx512;
    o.thin_part_tolerance = thin_part_tolerance;
    return o;
  }
  std::vector<double> ring = randomRing(group);  // kRing configurations of group.dof() values, row after row
  // Both arms as one group (tips right_gripper, left_gripper: 14 joints), among the boxes and
  // their mirror images (40), tolerance 1 cm; the link-obstacle pairs of both arms.
  JointGroup both{model, "base", {"right_gripper", "left_gripper"}};
  DistanceEngine engine_both{model, both, mirroredBoxes(), adjacentLinkExemptions(model)};
  std::vector<double> ring_both = randomRing(both);

  // The primitive-only model (baxter_primitive.urdf: no gripper), the same boxes and 1 cm: what the
  // gripper's spheres cost, in the same run.
  RobotModel primitive = RobotModel::fromUrdfFile(SAFEPLAN_SOURCE_DIR "/scenarios/robots/baxter/baxter_primitive.urdf");
  JointGroup primitive_group{primitive, "base", {"right_gripper"}};
  DistanceEngine engine_primitive{primitive, primitive_group, randomBoxes(), adjacentLinkExemptions(primitive)};
  // Self-collision with the model's own exemptions (baxter.self_collision.yaml), no obstacle:
  // the torso, pedestal and head pieces against the arm, and for both arms arm against arm.
  std::vector<SelfCollisionExemption> exemptions =
      loadSelfCollisionExemptions(SAFEPLAN_SOURCE_DIR "/scenarios/robots/baxter/baxter.self_collision.yaml", model);
  DistanceEngine engine_self{model, group, {}, exemptions};
  DistanceEngine engine_self_both{model, both, {}, exemptions};

  const double* config(std::size_t k) const { return ring.data() + (k & (kRing - 1)) * group.dof(); }
  const double* configBoth(std::size_t k) const { return ring_both.data() + (k & (kRing - 1)) * both.dof(); }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

// The balloons scenario (scenarios/balloons.yaml: two balloons on rods, two people, their
// parts included) and a ring of typical planner segments: 0.2 rad long in joint space, both
// ends free of contact.
struct ClearanceSetup {
  World world = loadWorld(SAFEPLAN_SOURCE_DIR "/scenarios/balloons.yaml");
  const Scene& scene = world.scene;
  DistanceEngine engine{*scene.robot, *scene.group, world.obstacles, scene.self_collision_exemptions};
  std::vector<Eigen::VectorXd> from, to;

  ClearanceSetup() {
    std::mt19937_64 rng(0x5afe0003ULL);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const JointGroup& g = *scene.group;
    auto ws = engine.makeWorkspace();
    DistanceReport r;
    auto free = [&](const Eigen::VectorXd& q) {
      engine.evaluate(q.data(), DistanceModel::Exact, *ws, r);
      return !r.in_collision && !r.self_collision;
    };
    while (from.size() < 256) {
      Eigen::VectorXd qa(static_cast<Eigen::Index>(g.dof())), dir(qa.size());
      for (Eigen::Index i = 0; i < qa.size(); ++i) {
        qa[i] = std::uniform_real_distribution<double>(g.lowerLimits()[i], g.upperLimits()[i])(rng);
        dir[i] = gauss(rng);
      }
      const Eigen::VectorXd qb = (qa + 0.2 * dir.normalized()).cwiseMax(g.lowerLimits()).cwiseMin(g.upperLimits());
      if (free(qa) && free(qb)) {
        from.push_back(qa);
        to.push_back(qb);
      }
    }
  }
};

const ClearanceSetup& clearanceSetup() {
  static const ClearanceSetup s;
  return s;
}

// `ranked`: pairs ranked by enclosing-sphere bounds (the default); otherwise every pair is
// evaluated at both ends first, as Algorithm 4 is written.
void BM_SegmentClearance(benchmark::State& state, DistanceModel model, bool ranked) {
  const ClearanceSetup& s = clearanceSetup();
  const SegmentClearance clearance(s.engine, {0.01, model, ranked});
  auto ws = clearance.makeWorkspace();
  std::size_t k = 0, evaluations = 0, collisions = 0;
  for (auto _ : state) {
    const std::size_t i = k++ % s.from.size();
    const ClearanceResult r = clearance.evaluate(s.from[i].data(), s.to[i].data(), *ws);
    benchmark::DoNotOptimize(r.weighted_clearance);
    evaluations += r.evaluations;
    collisions += r.collision ? 1 : 0;
  }
  const double n = state.iterations() > 0 ? static_cast<double>(state.iterations()) : 1.0;
  state.counters["evaluations"] = static_cast<double>(evaluations) / n;  // pair distances per segment
  state.counters["collision_frac"] = static_cast<double>(collisions) / n;
  state.counters["pairs"] = static_cast<double>(s.engine.linkSlots().size() * s.engine.obstacles().size());
}

// `both`: the both-arms group and its ring; otherwise the right arm.
void BM_ForwardKinematics(benchmark::State& state, bool both) {
  const Setup& s = setup();
  const JointGroup& group = both ? s.both : s.group;
  GroupKinematics kin(s.model, group);
  const std::vector<int>& tips = group.tipLinkIndices();
  std::size_t k = 0;
  for (auto _ : state) {
    kin.setConfiguration(both ? s.configBoth(k++) : s.config(k++));
    for (const int tip : tips) benchmark::DoNotOptimize(kin.rootTLink(tip).translation().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["dof"] = static_cast<double>(group.dof());
  state.counters["moving_links"] = static_cast<double>(group.movingLinks().size());
}

void BM_ObstacleDistancesWith(benchmark::State& state, const DistanceEngine& engine, DistanceModel model) {
  const Setup& s = setup();
  const bool both = &engine.group() == &s.both;
  const auto config = [&](std::size_t k) { return both ? s.configBoth(k) : s.config(k); };
  auto ws = engine.makeWorkspace();
  DistanceReport report;
  engine.obstacleDistances(config(0), model, *ws, report);  // size the report once
  std::size_t k = 0;
  std::size_t contacts = 0;
  for (auto _ : state) {
    engine.obstacleDistances(config(k++), model, *ws, report);
    benchmark::DoNotOptimize(report.min_distance);
    contacts += report.in_collision ? 1 : 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["spheres"] = static_cast<double>(engine.sphereCount());
  state.counters["link_slots"] = static_cast<double>(engine.linkSlots().size());
  state.counters["obstacles"] = static_cast<double>(engine.obstacles().size());
  state.counters["contact_frac"] =
      state.iterations() > 0 ? static_cast<double>(contacts) / static_cast<double>(state.iterations()) : 0.0;
}

void BM_ObstacleDistances(benchmark::State& state, DistanceModel model) {
  BM_ObstacleDistancesWith(state, setup().engine, model);
}
void BM_ObstacleDistancesBothArms(benchmark::State& state, DistanceModel model) {
  BM_ObstacleDistancesWith(state, setup().engine_both, model);
}
void BM_ObstacleDistancesPrimitiveModel(benchmark::State& state) {
  BM_ObstacleDistancesWith(state, setup().engine_primitive, DistanceModel::Spheres);
}
void BM_ObstacleDistancesPortable(benchmark::State& state) {
  BM_ObstacleDistancesWith(state, setup().engine_portable, DistanceModel::Spheres);
}
void BM_ObstacleDistancesUniform(benchmark::State& state) {
  BM_ObstacleDistancesWith(state, setup().engine_uniform, DistanceModel::Spheres);
}

void BM_ObstacleDistancesTolerance(benchmark::State& state, int centimetres) {
  BM_ObstacleDistancesWith(state, centimetres == 2 ? setup().engine_2cm : setup().engine_3cm, DistanceModel::Spheres);
}

// Self-collision per configuration (the planner's state check decides it exactly: the sphere
// model screens, FCL confirms), right arm and both arms, over the same rings of uniform
// configurations; contact_frac is the share found in contact.
void BM_SelfCollision(benchmark::State& state, bool both) {
  const Setup& s = setup();
  const DistanceEngine& engine = both ? s.engine_self_both : s.engine_self;
  auto ws = engine.makeWorkspace();
  std::size_t k = 0, contacts = 0;
  for (auto _ : state) {
    const bool c = engine.selfCollision(both ? s.configBoth(k) : s.config(k), *ws);
    ++k;
    benchmark::DoNotOptimize(c);
    contacts += c ? 1 : 0;
  }
  state.counters["pairs"] = static_cast<double>(engine.selfCollisionPairs().size());
  state.counters["contact_frac"] =
      state.iterations() > 0 ? static_cast<double>(contacts) / static_cast<double>(state.iterations()) : 0.0;
}

// Moving obstacles (the simulation's people and balloons, every control step): 24 obstacles,
// six of each shape, sizes of people's parts and balloons, in the right arm's region;
// setObstaclePoses() alternates between two sets of poses, against building a new engine at
// them (the alternative without it), alone and with the workspace a new engine also needs.
constexpr int kMovingObstacles = 24;
const char* const kSetPosesName = "BM_SetObstaclePoses/24_obstacles";
const char* const kNewEngineName = "BM_NewEngine/24_obstacles";
const char* const kNewEngineWorkspaceName = "BM_NewEngine/24_obstacles_with_workspace";

struct MovingSetup {
  std::vector<Obstacle> at[2];                 // the obstacles at either set of poses
  std::vector<Eigen::Isometry3d> poses[2];

  MovingSetup() {
    std::mt19937_64 rng(0x5afe0004ULL);
    std::uniform_real_distribution<double> size(0.05, 0.3), x(0.0, 1.2), y(-1.2, 0.4), z(-0.4, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (int i = 0; i < kMovingObstacles; ++i) {
      Obstacle o;
      o.name = "moving" + std::to_string(i);
      o.category = ObstacleCategory::Object;
      o.weight = defaultWeight(o.category);
      switch (i % 4) {
        case 0: o.shape = Shape::box(Eigen::Vector3d(size(rng), size(rng), size(rng))); break;
        case 1: o.shape = Shape::sphere(0.5 * size(rng)); break;
        case 2: o.shape = Shape::cylinder(0.5 * size(rng), 2.0 * size(rng)); break;
        default: o.shape = Shape::capsule(0.5 * size(rng), 2.0 * size(rng)); break;
      }
      for (int k = 0; k < 2; ++k) {
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear() = Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized().toRotationMatrix();
        pose.translation() = Eigen::Vector3d(x(rng), y(rng), z(rng));
        poses[k].push_back(pose);
        o.root_T_obstacle = pose;
        at[k].push_back(o);
      }
    }
  }
};

const MovingSetup& movingSetup() {
  static const MovingSetup s;
  return s;
}

void BM_SetObstaclePoses(benchmark::State& state) {
  const Setup& s = setup();
  const MovingSetup& m = movingSetup();
  DistanceEngine engine(s.model, s.group, m.at[0], adjacentLinkExemptions(s.model));
  std::size_t k = 0;
  for (auto _ : state) {
    engine.setObstaclePoses(m.poses[++k & 1]);
    benchmark::ClobberMemory();
  }
  state.counters["obstacles"] = static_cast<double>(engine.obstacles().size());
}

void BM_NewEngine(benchmark::State& state, bool with_workspace) {
  const Setup& s = setup();
  const MovingSetup& m = movingSetup();
  const std::vector<SelfCollisionExemption> exemptions = adjacentLinkExemptions(s.model);
  std::size_t k = 0;
  for (auto _ : state) {
    const DistanceEngine engine(s.model, s.group, m.at[++k & 1], exemptions);
    if (with_workspace) {
      auto ws = engine.makeWorkspace();
      benchmark::DoNotOptimize(ws.get());
    }
    benchmark::DoNotOptimize(&engine);
  }
}

// A console reporter that also keeps the real time per iteration of every benchmark of
// the run and prints the summary (and the ratio exact/spheres) at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  using benchmark::ConsoleReporter::ConsoleReporter;

  void ReportRuns(const std::vector<Run>& reports) override {
    ConsoleReporter::ReportRuns(reports);
    for (const Run& run : reports) {
      if (run.error_occurred || run.run_type != Run::RT_Iteration || run.iterations <= 0) continue;
      // Seconds per iteration (= per configuration), averaged over the repetitions.
      Sum& sum = seconds_per_iteration_[run.run_name.function_name];
      sum.real += run.real_accumulated_time / static_cast<double>(run.iterations);
      sum.cpu += run.cpu_accumulated_time / static_cast<double>(run.iterations);
      sum.count += 1;
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    std::ostream& out = GetOutputStream();
    const double fk = mean(kFkName), spheres = mean(kSpheresName), exact = mean(kExactName);
    out << "\nsummary (real time per configuration, this run):\n";
    if (fk > 0) out << "  forward kinematics, right arm: " << format("%.1f", fk * 1e9) << " ns\n";
    if (spheres > 0) out << "  obstacle distances, spheres:   " << format("%.3f", spheres * 1e6) << " us\n";
    if (exact > 0) out << "  obstacle distances, exact:     " << format("%.3f", exact * 1e6) << " us\n";
    if (const double portable = mean(kSpheresPortableName); portable > 0) {
      out << "  obstacle distances, spheres, portable loop (" << setup().engine_portable.sphereLoopName()
          << "): " << format("%.3f", portable * 1e6) << " us\n";
    }
    out << "  spheres in the model: " << setup().engine.sphereCount()
        << ", link slots: " << setup().engine.linkSlots().size()
        << ", obstacles: " << setup().engine.obstacles().size() << "\n";
    out << "  all-pairs sphere loop: " << setup().engine.sphereLoopName() << ", rounding margin "
        << format("%.2g", setup().engine.singlePrecisionMargin()) << " m\n";
    const double c_spheres = mean(kClearanceSpheresName), c_exact = mean(kClearanceExactName);
    if (c_spheres > 0) out << "  segment clearance, spheres:    " << format("%.3f", c_spheres * 1e6) << " us\n";
    if (c_exact > 0) out << "  segment clearance, exact:      " << format("%.3f", c_exact * 1e6) << " us\n";
    const double c_exact_all = mean(kClearanceExactAllName), c_spheres_all = mean(kClearanceSpheresAllName);
    if (c_spheres_all > 0) out << "  segment clearance, spheres, every pair at the ends: " << format("%.3f", c_spheres_all * 1e6) << " us\n";
    if (c_exact_all > 0) out << "  segment clearance, exact, every pair at the ends:   " << format("%.3f", c_exact_all * 1e6) << " us\n";
    if (c_spheres > 0 && c_exact > 0) {
      out << "ratio clearance exact/spheres (both ranked) = " << format("%.2f", c_exact / c_spheres) << "\n";
    }
    if (c_spheres_all > 0 && c_exact_all > 0) {
      out << "ratio clearance exact/spheres (both every pair) = " << format("%.2f", c_exact_all / c_spheres_all) << "\n";
    }
    if (c_spheres > 0 && c_exact_all > 0) {
      out << "ratio clearance exact every pair / spheres ranked = " << format("%.2f", c_exact_all / c_spheres) << "\n";
    }
    const double set_poses = mean(kSetPosesName), new_engine = mean(kNewEngineName);
    if (set_poses > 0) out << "  setObstaclePoses, 24 obstacles: " << format("%.3f", set_poses * 1e6) << " us\n";
    if (new_engine > 0) out << "  new engine, 24 obstacles:       " << format("%.3f", new_engine * 1e6) << " us\n";
    if (set_poses > 0 && new_engine > 0) {
      out << "ratio new engine/setObstaclePoses = " << format("%.0f", new_engine / set_poses) << "\n";
    }
    const double fk_both = mean(kFkBothName), spheres_both = mean(kSpheresBothName), exact_both = mean(kExactBothName);
    if (fk_both > 0) out << "  forward kinematics, both arms: " << format("%.1f", fk_both * 1e9) << " ns\n";
    if (spheres_both > 0) out << "  obstacle distances, both arms, spheres: " << format("%.3f", spheres_both * 1e6) << " us\n";
    if (exact_both > 0) out << "  obstacle distances, both arms, exact:   " << format("%.3f", exact_both * 1e6) << " us\n";
    out << "  both arms: spheres in the model: " << setup().engine_both.sphereCount()
        << ", link slots: " << setup().engine_both.linkSlots().size()
        << ", obstacles: " << setup().engine_both.obstacles().size() << "\n";
    if (spheres_both > 0 && exact_both > 0) {
      out << "ratio both arms exact/spheres = " << format("%.2f", exact_both / spheres_both) << "\n";
    }
    if (spheres > 0 && spheres_both > 0) {
      out << "ratio both arms/right arm, spheres (twice the links, twice the boxes) = "
          << format("%.2f", spheres_both / spheres) << "\n";
    }
    if (spheres > 0 && exact > 0) {
      out << "ratio exact/spheres = " << format("%.2f", exact / spheres) << "\n";
      out << "ratio exact/spheres (CPU time) = "
          << format("%.2f", mean(kExactName, true) / mean(kSpheresName, true)) << "\n";
    } else {
      out << "ratio exact/spheres = n/a (both distance benchmarks must run)\n";
    }
    out.flush();
  }

 private:
  struct Sum {
    double real = 0.0;  // [s per iteration], summed over repetitions
    double cpu = 0.0;
    int count = 0;
  };
  static std::string format(const char* fmt, double value) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, value);
    return buf;
  }
  // Mean over the repetitions of the real (or CPU) seconds per iteration; 0 when absent.
  double mean(const std::string& name, bool cpu = false) const {
    const auto it = seconds_per_iteration_.find(name);
    if (it == seconds_per_iteration_.end() || it->second.count == 0) return 0.0;
    return (cpu ? it->second.cpu : it->second.real) / it->second.count;
  }
  std::map<std::string, Sum> seconds_per_iteration_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark(kFkName, BM_ForwardKinematics, false)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark(kSpheresName, BM_ObstacleDistances, DistanceModel::Spheres)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(kExactName, BM_ObstacleDistances, DistanceModel::Exact)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(kClearanceSpheresName, BM_SegmentClearance, DistanceModel::Spheres, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(kClearanceExactName, BM_SegmentClearance, DistanceModel::Exact, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(kClearanceSpheresAllName, BM_SegmentClearance, DistanceModel::Spheres, false)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(kClearanceExactAllName, BM_SegmentClearance, DistanceModel::Exact, false)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(kSpheresPortableName, BM_ObstacleDistancesPortable)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_ObstacleDistances/spheres_primitive_model", BM_ObstacleDistancesPrimitiveModel)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_ObstacleDistances/spheres_uniform_1cm", BM_ObstacleDistancesUniform)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_ObstacleDistances/spheres_tolerance_2cm", BM_ObstacleDistancesTolerance, 2)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_ObstacleDistances/spheres_tolerance_3cm", BM_ObstacleDistancesTolerance, 3)
      ->Unit(benchmark::kMicrosecond);

  // Both arms, one 14-joint group (issue 12).
  benchmark::RegisterBenchmark(kFkBothName, BM_ForwardKinematics, true)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark(kSpheresBothName, BM_ObstacleDistancesBothArms, DistanceModel::Spheres)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(kExactBothName, BM_ObstacleDistancesBothArms, DistanceModel::Exact)
      ->Unit(benchmark::kMicrosecond);

  benchmark::RegisterBenchmark("BM_SelfCollision/right_arm", BM_SelfCollision, false)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_SelfCollision/both_arms", BM_SelfCollision, true)->Unit(benchmark::kMicrosecond);

  benchmark::RegisterBenchmark(kSetPosesName, BM_SetObstaclePoses)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(kNewEngineName, BM_NewEngine, false)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(kNewEngineWorkspaceName, BM_NewEngine, true)->Unit(benchmark::kMicrosecond);

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  setup();  // load the model and build the engines before any timing
  clearanceSetup();
  RatioReporter reporter(benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
