// Convex collision shapes in the simulation (issue 12): a small robot read from a URDF whose
// collisions are STL meshes (a torso fixed to the base, an arm on a revolute joint) among
// balloons and a convex block. The Bullet world builds; the fixed torso and the moving arm
// touch balloons; Bullet's closest distances to and from convex shapes agree with the
// polytopes' own signed distances; a frame with convex shapes is drawn and shows them.
//
// The Scenario is put together here rather than loaded from a file: the scenario file has no
// convex obstacle type, and loading builds the distance engine, which this test does not need
// (PhysicsWorld and the Renderer read the scene, the balloons, the floor and the camera only).
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "safeplan/geometry/convex_polytope.hpp"
#include "safeplan/model/joint_group.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/physics_world.hpp"
#include "safeplan/sim/renderer.hpp"

namespace safeplan::sim {
namespace {

namespace fs = std::filesystem;
using Triangle = std::array<Eigen::Vector3d, 3>;

// A binary STL file: an 80-byte header, the triangle count (uint32), then per triangle a
// 50-byte record: normal, three corners (12 little-endian floats) and a 2-byte attribute.
void writeBinaryStl(const fs::path& path, const std::vector<Triangle>& triangles) {
  std::string bytes(80, ' ');
  const auto count = static_cast<std::uint32_t>(triangles.size());
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const Triangle& t : triangles) {
    const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    float record[12];
    for (int k = 0; k < 3; ++k) record[k] = static_cast<float>(n[k]);
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) record[3 + 3 * c + k] = static_cast<float>(t[static_cast<std::size_t>(c)][k]);
    }
    bytes.append(reinterpret_cast<const char*>(record), sizeof record);
    bytes.append(2, '\0');
  }
  std::ofstream(path, std::ios::binary) << bytes;
}

// The same in ASCII, so that both forms of the reader are on the way into the simulation.
void writeAsciiStl(const fs::path& path, const std::vector<Triangle>& triangles) {
  std::ofstream out(path);
  out << "solid piece\n";
  for (const Triangle& t : triangles) {
    const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    out << "  facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n    outer loop\n";
    for (const Eigen::Vector3d& c : t) out << "      vertex " << c.x() << ' ' << c.y() << ' ' << c.z() << '\n';
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid piece\n";
}

// A regular octahedron of "radius" r about the origin: not a primitive of any kind.
std::vector<Triangle> octahedron(double r) {
  std::vector<Triangle> out;
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      for (int sz : {-1, 1}) {
        Triangle t{Eigen::Vector3d(sx * r, 0, 0), Eigen::Vector3d(0, sy * r, 0), Eigen::Vector3d(0, 0, sz * r)};
        if (sx * sy * sz < 0) std::swap(t[1], t[2]);  // counter-clockwise from outside
        out.push_back(t);
      }
    }
  }
  return out;
}

// A prism along x from x0 to x1 whose cross-section is the triangle (y, z) = (-w, -h),
// (w, -h), (0, h): a wedge, thinner at the top.
std::vector<Triangle> wedge(double x0, double x1, double w, double h) {
  const std::array<Eigen::Vector2d, 3> s{Eigen::Vector2d(-w, -h), Eigen::Vector2d(w, -h), Eigen::Vector2d(0, h)};
  const auto at = [&](double x, int i) { return Eigen::Vector3d(x, s[static_cast<std::size_t>(i)].x(), s[static_cast<std::size_t>(i)].y()); };
  std::vector<Triangle> out{{at(x0, 0), at(x0, 2), at(x0, 1)}, {at(x1, 0), at(x1, 1), at(x1, 2)}};
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    out.push_back({at(x0, i), at(x0, j), at(x1, j)});
    out.push_back({at(x0, i), at(x1, j), at(x1, i)});
  }
  return out;
}

// A URDF in a fresh folder: base -> torso (fixed, an octahedron of 0.15 m centred 0.1 m up)
// -> arm (revolute about z; a wedge from 0.1 to 0.5 m along x, 0.3 m up) -> tip (fixed, a
// sphere of 3 cm at x = 0.55 m, so that a primitive meets the convex block).
struct MeshRobot {
  fs::path dir;
  MeshRobot() {
    dir = fs::temp_directory_path() / ("safeplan_sim_mesh_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    writeBinaryStl(dir / "torso.stl", octahedron(0.15));
    writeAsciiStl(dir / "arm.stl", wedge(0.1, 0.5, 0.04, 0.05));
    const char* inertial = R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)";
    std::ofstream(dir / "meshbot.urdf") << R"(<?xml version="1.0"?>
<robot name="meshbot">
  <link name="base">)" << inertial << R"(</link>
  <joint name="torso_fixed" type="fixed"><parent link="base"/><child link="torso"/><origin xyz="0 0 0"/></joint>
  <link name="torso">)" << inertial << R"(
    <collision><origin xyz="0 0 0.1"/><geometry><mesh filename="torso.stl"/></geometry></collision>
  </link>
  <joint name="swing" type="revolute"><parent link="torso"/><child link="arm"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <link name="arm">)" << inertial << R"(
    <collision><geometry><mesh filename="arm.stl"/></geometry></collision>
  </link>
  <joint name="tip_fixed" type="fixed"><parent link="arm"/><child link="tip"/><origin xyz="0.55 0 0"/></joint>
  <link name="tip">)" << inertial << R"(
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
</robot>
)";
  }
  ~MeshRobot() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

Obstacle object(std::string name, Shape shape, const Eigen::Vector3d& position) {
  Obstacle o;
  o.name = std::move(name);
  o.shape = std::move(shape);
  o.root_T_obstacle.translation() = position;
  return o;
}

// Obstacles: 0/1 a balloon on a rod in the arm's sweep at +90 degrees, 2/3 a balloon leaning
// 5 mm into the torso's -x corner, 4 a convex block (a wedge standing up) near the tip's path
// at -45 degrees.
constexpr std::size_t kSweptBalloon = 0, kTorsoBalloon = 2, kBlock = 4;
constexpr double kFloor = -0.5, kBalloonRadius = 0.06, kTorsoBalloonRadius = 0.08;

Scenario meshScenario(const MeshRobot& files) {
  Scenario sc;
  auto robot = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile((files.dir / "meshbot.urdf").string()));
  sc.scene.group = std::make_shared<const JointGroup>(*robot, "base", std::vector<std::string>{"tip"});
  sc.scene.robot = robot;
  sc.floor_z = kFloor;
  const auto balloon = [&](const std::string& name, const Eigen::Vector3d& centre, double radius) {
    const double top = centre.z() - radius;  // the rod stands from the floor to the sphere
    sc.scene.obstacles.push_back(object(name, Shape::sphere(radius), centre));
    sc.scene.obstacles.push_back(
        object(name + "_rod", Shape::cylinder(0.005, top - kFloor), Eigen::Vector3d(centre.x(), centre.y(), 0.5 * (top + kFloor))));
    BalloonSpec spec;
    spec.balloon = sc.scene.obstacles.size() - 2;
    spec.rod = sc.scene.obstacles.size() - 1;
    sc.simulation.balloons.push_back(spec);
  };
  balloon("swept", Eigen::Vector3d(0.0, 0.3, 0.3), kBalloonRadius);
  balloon("leaning", Eigen::Vector3d(-0.225, 0.0, 0.1), kTorsoBalloonRadius);
  std::vector<Eigen::Vector3d> corners;
  for (const Triangle& t : wedge(-0.1, 0.1, 0.06, 0.05)) corners.insert(corners.end(), t.begin(), t.end());
  for (Eigen::Vector3d& c : corners) c = Eigen::Vector3d(c.y(), c.z(), c.x());  // stand it up: its length along z
  sc.scene.obstacles.push_back(object("block", Shape::convex(ConvexPolytope::hullOf(corners)), Eigen::Vector3d(0.32, -0.32, 0.25)));
  sc.start = Eigen::VectorXd::Zero(1);
  sc.simulation.camera.position = Eigen::Vector3d(1.0, 0.9, 0.8);
  sc.simulation.camera.target = Eigen::Vector3d(0.1, 0.0, 0.15);
  return sc;
}

int linkIndex(const RobotModel& robot, const std::string& name) {
  for (std::size_t l = 0; l < robot.links().size(); ++l) {
    if (robot.links()[l].name == name) return static_cast<int>(l);
  }
  ADD_FAILURE() << "no link " << name;
  return 0;
}

TEST(SimMesh, ConvexLinksAndObstaclesBuildAndTouchBalloons) {
  const MeshRobot files;
  const Scenario sc = meshScenario(files);
  const RobotModel& robot = *sc.scene.robot;
  ASSERT_EQ(robot.links()[static_cast<std::size_t>(linkIndex(robot, "torso"))].collisions.front().shape.type, ShapeType::Convex);
  ASSERT_EQ(robot.links()[static_cast<std::size_t>(linkIndex(robot, "arm"))].collisions.front().shape.type, ShapeType::Convex);
  PhysicsWorld world(sc);
  // The arm swings to +90 degrees, through the swept balloon.
  world.setTargets(Eigen::VectorXd::Constant(1, 1.57), Eigen::VectorXd::Zero(1));
  std::set<std::pair<std::string, std::string>> touched;
  for (int i = 0; i < 1500; ++i) {
    world.step();
    for (const Contact& c : world.contacts()) {
      if (c.impulse > 0) touched.insert({c.link, c.other});
    }
  }
  // The fixed torso (part of the robot's base body) pushes the balloon leaning into it away,
  // and the moving arm pushes the other one.
  EXPECT_TRUE(touched.count({"torso", "leaning"})) << "the convex torso never touched the balloon in it";
  EXPECT_TRUE(touched.count({"arm", "swept"})) << "the convex arm never touched the balloon in its way";
  EXPECT_GT((world.balloonCentre(0) - world.balloonRestCentre(0)).norm(), 0.02) << "the swept balloon did not move";
  EXPECT_GT((world.balloonCentre(1) - world.balloonRestCentre(1)).norm(), 0.002) << "the leaning balloon was not pushed out";
  EXPECT_GT(world.groupPositions()[0], 0.5) << "the arm did not swing";
}

// Bullet's closest distances (GJK on the hull shrunk by the margin, less the margin) against
// the polytopes' exact signed distances of sphere centres, less the radius: a convex link to a
// sphere, and a sphere link to a convex obstacle. In front of a face the two agree but for
// Bullet's float accuracy; near an edge or corner the margin's rounding adds at most
// (sqrt 3 - 1) x 0.5 mm; GJK's own stopping rule leaves up to a few millimetres
// (test_sim_world), so 3 mm.
TEST(SimMesh, ClosestDistancesOfConvexShapesMatchThePolytopes) {
  const MeshRobot files;
  const Scenario sc = meshScenario(files);
  const RobotModel& robot = *sc.scene.robot;
  PhysicsWorld world(sc);
  const int torso = linkIndex(robot, "torso"), arm = linkIndex(robot, "arm"), tip = linkIndex(robot, "tip");
  const auto polytopeDistance = [&](int link, const Eigen::Vector3d& centre, double radius) {
    const CollisionPrimitive& p = robot.links()[static_cast<std::size_t>(link)].collisions.front();
    const Eigen::Isometry3d root_T_shape = world.linkPoses()[static_cast<std::size_t>(link)] * p.link_T_shape;
    return p.shape.polytope->signedDistance(root_T_shape.inverse() * centre) - radius;
  };
  int compared = 0;
  for (const double q : {-1.2, -0.9, -0.785, -0.6, -0.3, 0.0, 0.4, 0.8, 1.0, 1.2}) {
    world.resetRobot(Eigen::VectorXd::Constant(1, q));
    const Eigen::Vector3d swept = world.obstacles()[kSweptBalloon].root_T_obstacle.translation();
    const Eigen::Vector3d leaning = world.obstacles()[kTorsoBalloon].root_T_obstacle.translation();
    const double arm_expected = polytopeDistance(arm, swept, kBalloonRadius);
    EXPECT_NEAR(world.closestDistance(arm, kSweptBalloon), arm_expected, 3e-3) << "arm / swept at q = " << q;
    // The tip's sphere against the convex block.
    const Obstacle& block = world.obstacles()[kBlock];
    const Eigen::Vector3d tip_centre = world.linkPoses()[static_cast<std::size_t>(tip)].translation();
    const double block_expected = block.shape.polytope->signedDistance(block.root_T_obstacle.inverse() * tip_centre) - 0.03;
    if (block_expected > 0) {
      EXPECT_NEAR(world.closestDistance(tip, kBlock), block_expected, 3e-3) << "tip / block at q = " << q;
      ++compared;
    }
    // The torso, fixed: the same at every q, and overlapping the leaning balloon by 5 mm (EPA).
    EXPECT_NEAR(world.closestDistance(torso, kTorsoBalloon), polytopeDistance(torso, leaning, kTorsoBalloonRadius), 3e-3);
    ++compared;
  }
  EXPECT_GT(compared, 15);
  world.resetRobot(Eigen::VectorXd::Constant(1, -0.785));  // the tip right next to the block
  EXPECT_LT(world.closestDistance(tip, kBlock), 0.1);
}

// With a margin of 1 cm the hulls are still not inflated (Bullet's margin alone would make
// every distance 1 cm shorter): a hull is shrunk by the margin first, which only rounds its
// edges and corners, so Bullet's distance is never below the polytope's (but for GJK's
// accuracy) and above it by at most what the rounding takes off a corner, (sqrt 3 - 1) x the
// margin for an octahedron's (its shrunk vertex is sqrt 3 x the margin in).
TEST(SimMesh, TheMarginDoesNotInflateAConvexHull) {
  const MeshRobot files;
  const Scenario sc = meshScenario(files);
  const RobotModel& robot = *sc.scene.robot;
  PhysicsOptions options;
  options.shape_margin = 0.01;
  PhysicsWorld world(sc, options);
  const int torso = linkIndex(robot, "torso"), arm = linkIndex(robot, "arm");
  const auto polytopeDistance = [&](int link, const Eigen::Vector3d& centre, double radius) {
    const CollisionPrimitive& p = robot.links()[static_cast<std::size_t>(link)].collisions.front();
    const Eigen::Isometry3d root_T_shape = world.linkPoses()[static_cast<std::size_t>(link)] * p.link_T_shape;
    return p.shape.polytope->signedDistance(root_T_shape.inverse() * centre) - radius;
  };
  const double rounding = (std::sqrt(3.0) - 1.0) * options.shape_margin;
  for (const double q : {-0.5, 0.0, 0.5, 1.0, 1.3}) {
    world.resetRobot(Eigen::VectorXd::Constant(1, q));
    const Eigen::Vector3d swept = world.obstacles()[kSweptBalloon].root_T_obstacle.translation();
    const double expected = polytopeDistance(arm, swept, kBalloonRadius);
    const double bullet = world.closestDistance(arm, kSweptBalloon);
    EXPECT_GT(bullet, expected - 2e-3) << "inflated at q = " << q;
    EXPECT_LT(bullet, expected + rounding + 2e-3) << "shrunk too much at q = " << q;
  }
  const Eigen::Vector3d leaning = world.obstacles()[kTorsoBalloon].root_T_obstacle.translation();
  const double expected = polytopeDistance(torso, leaning, kTorsoBalloonRadius);
  EXPECT_GT(world.closestDistance(torso, kTorsoBalloon), expected - 2e-3);
  EXPECT_LT(world.closestDistance(torso, kTorsoBalloon), expected + rounding + 2e-3);
}

std::size_t differingPixels(const Image& a, const Image& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) n += std::memcmp(&a.rgba[i], &b.rgba[i], 3) != 0;
  return n;
}

TEST(SimMesh, ConvexShapesAreRendered) {
  const MeshRobot files;
  const Scenario sc = meshScenario(files);
  PhysicsWorld world(sc);
  world.resetRobot(Eigen::VectorXd::Constant(1, 0.4));
  const std::array<std::uint8_t, 4> marker{255, 0, 255, 255};
  Renderer renderer(320, 240, marker);
  const SceneView full = viewOf(world);
  const Image with = renderer.render(full);  // a copy: the renderer reuses its image
  std::size_t marked = 0;
  for (std::size_t i = 0; i < with.rgba.size(); i += 4) marked += std::memcmp(&with.rgba[i], marker.data(), 3) == 0;
  EXPECT_EQ(marked, 0u) << "pixels OpenGL never wrote";

  // Without the convex block the frame changes where the block was, and it was drawn in the
  // obstacles' colour there.
  SceneView no_block = full;
  no_block.obstacles.erase(no_block.obstacles.begin() + static_cast<std::ptrdiff_t>(kBlock));
  const Image without_block = renderer.render(no_block);
  EXPECT_GT(differingPixels(with, without_block), 200u) << "the convex block was not drawn";
  const auto centre = renderer.project(sc.simulation.camera, world.obstacles()[kBlock].root_T_obstacle.translation());
  ASSERT_TRUE(centre);
  const auto x = static_cast<int>(centre->x()), y = static_cast<int>(centre->y());
  const auto p = with.at(x, y), q = without_block.at(x, y);
  EXPECT_TRUE(p[0] != q[0] || p[1] != q[1] || p[2] != q[2]) << "the block's centre pixel did not change";

  // Without the robot (its convex torso and arm and its tip sphere) it changes too: the
  // torso's centre is robot-coloured only with it.
  SceneView no_robot = full;
  no_robot.robot = nullptr;
  const Image without_robot = renderer.render(no_robot);
  EXPECT_GT(differingPixels(with, without_robot), 500u) << "the convex links were not drawn";
  const auto torso = renderer.project(sc.simulation.camera, Eigen::Vector3d(0, 0, 0.1));
  ASSERT_TRUE(torso);
  const auto t = with.at(static_cast<int>(torso->x()), static_cast<int>(torso->y()));
  const auto u = without_robot.at(static_cast<int>(torso->x()), static_cast<int>(torso->y()));
  EXPECT_TRUE(t[0] != u[0] || t[1] != u[1] || t[2] != u[2]) << "the torso's centre pixel did not change";
  // Flat shading: the robot's colour at two brightnesses at least (faces facing the light
  // differently), so the normals are per face and not all alike.
  std::set<std::array<std::uint8_t, 3>> robot_shades;
  for (std::size_t i = 0; i < with.rgba.size(); i += 4) {
    if (std::memcmp(&with.rgba[i], &without_robot.rgba[i], 3) != 0) robot_shades.insert({with.rgba[i], with.rgba[i + 1], with.rgba[i + 2]});
  }
  EXPECT_GE(robot_shades.size(), 3u);
}

}  // namespace
}  // namespace safeplan::sim
