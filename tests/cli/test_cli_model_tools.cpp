// The robot-model tools of issue 12: `safeplan hull` (how the torso pieces were made),
// `safeplan self-pairs` (how the exemptions were chosen) and `safeplan ik` (how scenario
// endpoints are chosen), each through the built tool.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "input_support.hpp"
#include "safeplan/geometry/convex_polytope.hpp"
#include "safeplan/geometry/stl_file.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

using test::run;

const std::string kReferencePiece = SAFEPLAN_SOURCE_DIR "/../shared/reference/baxter/vamp-model/meshes/torso/base_link_collision_1.stl";

// The shipped piece is what `hull` makes of Rethink's: the same convex set.
TEST(ModelTools, HullWritesTheShippedTorsoPieceFromRethinksMesh) {
  if (!std::filesystem::exists(kReferencePiece)) GTEST_SKIP() << "no " << kReferencePiece;
  test::TempDir dir;
  const std::string out = (dir.path() / "piece.stl").string();
  const auto r = run("hull " + kReferencePiece + " --name torso_piece_1 --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["vertices"], 86);
  const auto written = ConvexPolytope::hullOf(readStlFile(out));
  const auto shipped = ConvexPolytope::hullOf(readStlFile(test::sourcePath("scenarios/robots/baxter/meshes/torso_piece_1.stl")));
  // The same convex set: the same vertices (copied from the input, so exact), each inside the
  // other's hull. Not the same bytes: the facet normals and the triangle order come from
  // floating-point planes, which differ in the last bits between processors (-march=native).
  ASSERT_EQ(written->vertices().size(), shipped->vertices().size());
  for (const Eigen::Vector3d& v : shipped->vertices()) EXPECT_LE(written->planeDistance(v), 1e-9);
  for (const Eigen::Vector3d& v : written->vertices()) EXPECT_LE(shipped->planeDistance(v), 1e-9);
  // Every input vertex is inside the hull (conservative).
  for (const Eigen::Vector3d& v : readStlFile(kReferencePiece)) EXPECT_LE(written->planeDistance(v), 1e-9);
  test::expectBadInput("hull " + kReferencePiece + " --scale -1 --out " + out, "--scale", "positive");
}

// Tuck has only exempt pairs in contact; the folded forearm does not.
TEST(ModelTools, SelfPairsSeparatesTheExemptPairsFromAFoldedForearm) {
  const std::string urdf = test::baxterUrdf();
  const auto r = run("self-pairs " + urdf + " --samples 200 --q right_s0=1.2,right_e0=0.9,right_e1=1.9,right_w1=-0.2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool forearm_in_torso = false;
  for (const auto& c : j["contacts_at_q"]) {
    forearm_in_torso |= c[0] == "torso" && (c[1] == "right_wrist" || c[1] == "right_hand");
  }
  EXPECT_TRUE(forearm_in_torso) << j["contacts_at_q"].dump();
  // A pair joined by a joint (w2: the lower forearm and the wrist) touches everywhere; one
  // with no joint between its links (the hand and its gripper) keeps one relative pose, so
  // it is not a pair to check at all.
  bool adjacent_always = false, rigid_listed = false;
  for (const auto& p : j["pairs"]) {
    if (p["links"][0] == "right_lower_forearm" && p["links"][1] == "right_wrist") adjacent_always = p["contact_fraction"] == 1.0;
    rigid_listed |= p["links"][0] == "right_hand" && p["links"][1] == "right_gripper_base";
  }
  EXPECT_TRUE(adjacent_always);
  EXPECT_FALSE(rigid_listed);
}

// Every solution printed reaches the pose and is free, the best clearance first.
TEST(ModelTools, IkPrintsFreeSolutionsThatReachThePoseBestFirst) {
  const std::string scene = test::sourcePath("scenarios/default.yaml");
  const auto r = run("ik " + scene + " --link right_gripper --position 0.7,-0.5,0.3 --position-tolerance 0.01 --attempts 20 --keep 4");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GE(j["solutions"].size(), 2u);
  const World world = loadWorld(scene);
  const JointGroup& group = *world.scene.group;
  GroupKinematics fk(*world.scene.robot, group, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(world.scene.robot->joints().size())));
  double previous = 1e9;
  for (const auto& s : j["solutions"]) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(group.dof()));
    for (std::size_t i = 0; i < group.dof(); ++i) q[static_cast<Eigen::Index>(i)] = s["joints"][group.jointNames()[i]].get<double>();
    fk.setConfiguration(q.data());
    const Eigen::Vector3d tip = fk.rootTLink(world.scene.robot->linkIndex("right_gripper")).translation();
    EXPECT_LT((tip - Eigen::Vector3d(0.7, -0.5, 0.3)).norm(), 0.01);
    EXPECT_GT(s["weighted_clearance"].get<double>(), 0.0);
    EXPECT_LE(s["weighted_clearance"].get<double>(), previous);
    previous = s["weighted_clearance"].get<double>();
  }
  test::expectBadInput("ik " + scene + " --link torso --position 0,0,0", "--link", "not a link the group moves");
  test::expectBadInput("ik " + scene + " --link right_gripper --position 1,2", "--position", "three numbers");
}

}  // namespace
}  // namespace safeplan
