// URDF collision meshes (issue 12): the STL reader (binary and ASCII, and every way a file can
// be wrong), the convex hull of a mesh and its distances, and a URDF's <mesh> elements resolved
// (relative, package://) and read, with one-line errors naming the URDF, its line and the mesh.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "safeplan/base/error.hpp"
#include "safeplan/geometry/convex_polytope.hpp"
#include "safeplan/geometry/stl_file.hpp"
#include "safeplan/model/robot_model.hpp"
#include "input_support.hpp"
#include "stl_support.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

using test::asciiStl;
using test::binaryStl;
using test::boxTriangles;
using test::expectInputError;
using test::TempDir;

// Exact signed distance to an axis-aligned box, from first principles.
double boxDistance(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  const Vector3d nearest = p.cwiseMax(lo).cwiseMin(hi);
  if (nearest != p) return (p - nearest).norm();
  double depth = INFINITY;
  for (int i = 0; i < 3; ++i) depth = std::min({depth, p[i] - lo[i], hi[i] - p[i]});
  return -depth;
}

const Vector3d kLo(-0.1, -0.2, 0.0), kHi(0.3, 0.2, 0.05);

TEST(StlFile, BinaryAndAsciiGiveTheSameTriangles) {
  TempDir dir;
  const std::vector<Vector3d> box = boxTriangles(kLo, kHi);
  const std::vector<Vector3d> b = readStlFile(dir.write("b.stl", binaryStl(box)));
  const std::vector<Vector3d> a = readStlFile(dir.write("a.stl", asciiStl(box)));
  ASSERT_EQ(b.size(), box.size());
  ASSERT_EQ(a.size(), box.size());
  for (std::size_t i = 0; i < box.size(); ++i) {
    EXPECT_LT((b[i] - box[i]).norm(), 1e-7);  // float precision
    EXPECT_LT((a[i] - box[i]).norm(), 1e-6);  // printed with 6 decimals
  }
  // A binary file whose header happens to start with "solid" is still binary (its size says so).
  std::string tricky = binaryStl(box);
  tricky.replace(0, 5, "solid");
  EXPECT_EQ(readStlFile(dir.write("tricky.stl", tricky)).size(), box.size());
}

TEST(StlFile, EveryBadFileIsOneErrorNamingIt) {
  TempDir dir;
  const std::string good = binaryStl(boxTriangles(kLo, kHi));
  struct Case {
    std::string name, bytes, expect;
    int line;
  };
  std::string nan_binary = good;
  const float nan = NAN;
  std::memcpy(&nan_binary[84 + 12 + 4], &nan, 4);
  const std::vector<Case> cases = {
      {"empty.stl", "", "empty", 0},
      {"garbage.stl", std::string("\x7f\x45\x4c\x46 binary junk", 16), "not an STL file", 1},
      {"truncated.stl", good.substr(0, good.size() - 7), "not an STL file", 1},
      {"nan.stl", nan_binary, "not a finite number", 0},
      {"no_triangle.stl", "solid x\nendsolid x\n", "no triangle", 0},
      {"bad_number.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n", "three finite numbers", 4},
      {"two_vertices.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n",
       "exactly 3 vertices", 7},
      {"unended.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n",
       "without 'endsolid'", 8},
      {"words.stl", "lorem ipsum dolor\nsit amet\n", "not an STL file", 1},
      {"picture.stl", test::pngHeader(), "not an STL file", 2},  // "\x89PNG\r\n" then a control byte
      // Binary files whose triangle count disagrees with their size, their header begun with
      // "solid" as many exporters write it: not ASCII either, at the first byte no text has
      // (the count's zero bytes: on line 1 after a count of 11, a vertical tab; on line 2 after
      // a count of 10, a newline).
      {"solid_count.stl", test::withTriangleCount(binaryStl(boxTriangles(kLo, kHi), "solid part"), 11), "not an STL file", 1},
      {"solid_newline.stl", test::withTriangleCount(binaryStl(boxTriangles(kLo, kHi), "solid part"), 10), "not an STL file",
       2},
  };
  for (const Case& c : cases) {
    const std::string path = dir.write(c.name, c.bytes);
    const InputError e = expectInputError([&] { readStlFile(path); });
    EXPECT_EQ(e.source(), path) << c.name;
    EXPECT_EQ(e.line(), c.line) << c.name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << c.name << ": " << e.what();
    const std::string what = e.what();
    EXPECT_TRUE(std::all_of(what.begin(), what.end(), [](char b) { return static_cast<unsigned char>(b) >= 0x20 && b != 0x7f; }))
        << c.name << ": control bytes in the message";
  }
  // Text that is not ASCII (a UTF-8 name) is still an ASCII STL file.
  EXPECT_EQ(readStlFile(dir.write("utf8.stl", "solid \xc3\xa4rm\n" + asciiStl(boxTriangles(kLo, kHi)).substr(10))).size(), 36u);
  EXPECT_NE(std::string(expectInputError([&] { readStlFile((dir.path() / "missing.stl").string()); }).what()).find("does not exist"),
            std::string::npos);
  EXPECT_NE(std::string(expectInputError([&] { readStlFile(dir.path().string()); }).what()).find("not a regular file"),
            std::string::npos);
}

TEST(ConvexPolytope, HullOfABoxHasItsFacesAndExactDistances) {
  const auto box = ConvexPolytope::hullOf(boxTriangles(kLo, kHi));
  EXPECT_EQ(box->vertices().size(), 8u);
  EXPECT_EQ(box->triangles().size(), 12u);
  EXPECT_EQ(box->planeNormals().size(), 6u);
  EXPECT_NEAR(box->boundingRadius(), Vector3d(0.3, 0.2, 0.05).norm(), 1e-15);
  // Outward triangles: the normal of each points away from the box's centre.
  const Vector3d centre = 0.5 * (kLo + kHi);
  for (const auto& t : box->triangles()) {
    const auto& v = box->vertices();
    const Vector3d n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
    EXPECT_GT(n.dot(v[t[0]] - centre), 0.0);
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 0; i < 2000; ++i) {
    const Vector3d p(u(rng), u(rng), u(rng) * 0.3);
    const double exact = boxDistance(p, kLo, kHi);
    EXPECT_NEAR(box->signedDistance(p), exact, 1e-12) << p.transpose();
    EXPECT_LE(box->planeDistance(p), exact + 1e-12) << p.transpose();  // a lower bound outside
    if (exact <= 0.0) {
      EXPECT_NEAR(box->planeDistance(p), exact, 1e-12);  // exact inside
    }
  }
}

TEST(ConvexPolytope, HullEnclosesEveryPointAndRefusesFlatOrBadInput) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.1);
  std::vector<Vector3d> cloud;
  for (int i = 0; i < 200; ++i) cloud.emplace_back(g(rng), g(rng), 0.3 * g(rng));
  const auto hull = ConvexPolytope::hullOf(cloud);
  EXPECT_LT(hull->vertices().size(), cloud.size());
  for (const Vector3d& p : cloud) EXPECT_LE(hull->planeDistance(p), 1e-12);
  EXPECT_THROW(ConvexPolytope::hullOf({Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(1, 1, 0)}),
               std::invalid_argument);  // flat
  EXPECT_THROW(ConvexPolytope::hullOf({Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0)}), std::invalid_argument);
  EXPECT_THROW(ConvexPolytope::hullOf({Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, NAN)}),
               std::invalid_argument);
}

// Baxter's shell as VAMP ships it (../shared/reference): seven convex pieces, some not closed
// and none exactly convex; each is read and its hull holds every one of its vertices.
TEST(ConvexPolytope, BaxtersShellPiecesLoadAsHulls) {
  const std::string root = test::sourcePath("../shared/reference/baxter/vamp-model/meshes/");
  double most_concave = 0.0;
  for (const std::string piece : {"torso/base_link_collision_1.stl", "torso/base_link_collision_2.stl",
                                  "torso/base_link_collision_3.stl", "torso/base_link_collision_6.stl",
                                  "torso/base_link_collision_7.stl", "base/pedestal_link_collision_1.stl",
                                  "base/pedestal_link_collision_2.stl"}) {
    const std::vector<Vector3d> corners = readStlFile(root + piece);
    const auto hull = ConvexPolytope::hullOf(corners);
    EXPECT_GE(hull->planeNormals().size(), 4u) << piece;
    double outside = -INFINITY;
    for (const Vector3d& c : corners) outside = std::max(outside, hull->planeDistance(c));
    EXPECT_LE(outside, 1e-12) << piece;
    // How far the piece is from convex: the deepest of its triangles' centroids inside its
    // hull (0 for a convex mesh, whose every face lies on the hull).
    double deepest = 0.0;
    for (std::size_t t = 0; t < corners.size(); t += 3) {
      deepest = std::max(deepest, -hull->planeDistance((corners[t] + corners[t + 1] + corners[t + 2]) / 3.0));
    }
    most_concave = std::max(most_concave, deepest);
    std::printf("%s: %zu vertices on the hull, a face %.4f m inside it\n", piece.c_str(), hull->vertices().size(), deepest);
  }
  // The published pieces are not convex (so the hull, not the mesh, is the shape).
  EXPECT_GT(most_concave, 0.01);
}

const char* kMeshUrdf = R"(<?xml version="1.0"?>
<robot name="meshy">
  <link name="base">
    <collision><geometry><mesh filename="MESH_BASE"/></geometry></collision>
  </link>
  <link name="arm">
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
    <collision><geometry><mesh filename="MESH_ARM" scale="2 1 1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>
)";

std::string meshUrdf(const std::string& base, const std::string& arm) {
  std::string urdf = kMeshUrdf;
  urdf.replace(urdf.find("MESH_BASE"), 9, base);
  urdf.replace(urdf.find("MESH_ARM"), 8, arm);
  return urdf;
}

TEST(UrdfMeshes, RelativeAndPackageNamesAreReadAsScaledHulls) {
  TempDir dir;
  dir.write("meshy_description/meshes/box.stl", binaryStl(boxTriangles(kLo, kHi)));
  dir.write("meshy_description/meshes/arm.stl", asciiStl(boxTriangles(Vector3d(0, -0.02, 0), Vector3d(0.1, 0.02, 0.04))));
  const std::string path = dir.write("meshy_description/urdf/meshy.urdf",
                                     meshUrdf("../meshes/box.stl", "package://meshy_description/meshes/arm.stl"));
  // package:// found among the URDF's ancestors (the folder named like the package).
  const RobotModel model = RobotModel::fromUrdfFile(path);
  const Link& base = model.links()[static_cast<std::size_t>(model.linkIndex("base"))];
  const Link& arm = model.links()[static_cast<std::size_t>(model.linkIndex("arm"))];
  ASSERT_EQ(base.collisions.size(), 1u);
  ASSERT_EQ(arm.collisions.size(), 2u);
  EXPECT_EQ(base.collisions[0].shape.type, ShapeType::Convex);
  EXPECT_EQ(arm.collisions[1].shape.type, ShapeType::Convex);
  EXPECT_NEAR(arm.collisions[1].shape.polytope->upper().x(), 0.2, 1e-7);  // scale 2 along x
  EXPECT_NEAR(base.collisions[0].shape.boundingRadius(), Vector3d(0.3, 0.2, 0.05).norm(), 1e-7);

  // package:// through $SAFEPLAN_PACKAGE_PATH, from a URDF elsewhere (no ancestor holds it).
  TempDir other;
  const std::string elsewhere = other.write("elsewhere/meshy.urdf", meshUrdf("package://meshy_description/meshes/box.stl",
                                                                           "package://meshy_description/meshes/arm.stl"));
  EXPECT_THROW(RobotModel::fromUrdfFile(elsewhere), InputError);
  ::setenv("SAFEPLAN_PACKAGE_PATH", ("/nonexistent:" + dir.path().string()).c_str(), 1);
  EXPECT_EQ(RobotModel::fromUrdfFile(elsewhere).links().size(), 2u);
  ::unsetenv("SAFEPLAN_PACKAGE_PATH");
}

TEST(UrdfMeshes, EveryBadMeshIsOneErrorNamingTheUrdfItsLineAndTheMesh) {
  TempDir dir;
  const std::string good = dir.write("good.stl", binaryStl(boxTriangles(kLo, kHi)));
  dir.write("flat.stl", binaryStl({Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 0),
                                   Vector3d(1, 1, 0), Vector3d(0, 1, 0)}));
  dir.write("junk.stl", "this is no mesh\n");
  dir.write("empty.stl", "");
  dir.write("picture.stl", test::pngHeader());
  dir.write("solid_count.stl", test::withTriangleCount(binaryStl(boxTriangles(kLo, kHi), "solid part"), 10));
  dir.write("arm.dae", "<COLLADA/>");
  struct Case {
    std::string arm, expect;
  };
  const std::vector<Case> cases = {
      {"missing.stl", "no such file"},
      {"junk.stl", "not an STL file"},
      {"empty.stl", "empty"},
      {"picture.stl", "not an STL file"},
      {"solid_count.stl", "not an STL file"},
      {"flat.stl", "no volume"},
      {"arm.dae", "only STL"},
      {"package://nowhere/arm.stl", "package 'nowhere' not found"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.write("robot.urdf", meshUrdf("good.stl", c.arm));
    const InputError e = expectInputError([&] { RobotModel::fromUrdfFile(path); });
    const std::string what = e.what();
    EXPECT_EQ(e.source(), path) << what;
    EXPECT_EQ(e.line(), 8) << what;  // the second collision mesh of link 'arm'
    EXPECT_NE(what.find("link 'arm'"), std::string::npos) << what;
    EXPECT_NE(what.find(c.arm), std::string::npos) << what;
    EXPECT_NE(what.find(c.expect), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;  // one line
  }
  std::string zero = meshUrdf("good.stl", "good.stl");
  zero.replace(zero.find("scale=\"2 1 1\""), 13, "scale=\"0 1 1\"");
  const InputError e = expectInputError([&] { RobotModel::fromUrdfFile(dir.write("zero.urdf", zero)); });
  EXPECT_NE(std::string(e.what()).find("scale"), std::string::npos) << e.what();
}

TEST(UrdfMeshes, AnUnreadableMeshIsOneErrorNamingTheUrdfItsLineAndTheMesh) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root, who reads a file whatever its mode";
  TempDir dir;
  dir.write("good.stl", binaryStl(boxTriangles(kLo, kHi)));
  const std::string locked = dir.write("locked.stl", binaryStl(boxTriangles(kLo, kHi)));
  ASSERT_EQ(::chmod(locked.c_str(), 0), 0);
  const std::string path = dir.write("robot.urdf", meshUrdf("good.stl", "locked.stl"));
  const InputError e = expectInputError([&] { RobotModel::fromUrdfFile(path); });
  EXPECT_EQ(e.source(), path) << e.what();
  EXPECT_EQ(e.line(), 8) << e.what();
  EXPECT_NE(std::string(e.what()).find(locked + ": cannot open the mesh file"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace safeplan
