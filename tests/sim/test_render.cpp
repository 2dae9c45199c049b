// Off-screen rendering (issue 5): a frame of the balloons scenario is drawn (no pixel keeps
// the marker colour the buffer was filled with), and the robot base and a balloon centre
// project onto pixels of their own colours. PNG output round-trips. A still frame at a time
// is the library's, written whole.
#include <gtest/gtest.h>

#include <png.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <unistd.h>

#include "safeplan/base/error.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/physics_world.hpp"
#include "safeplan/sim/renderer.hpp"
#include "safeplan/sim/still_frame.hpp"
#include "test_support.hpp"

namespace safeplan::sim {
namespace {

const Scenario& balloons() {
  static const Scenario s = loadScenario(test::sourcePath("scenarios/balloons.yaml"));
  return s;
}

// Shading scales a colour's brightness and keeps its chromaticity (r, g, b) / (r + g + b):
// no specular light. The palette colour whose chromaticity is nearest the pixel's.
Eigen::Vector3d chroma(double r, double g, double b) { return Eigen::Vector3d(r, g, b) / std::max(r + g + b, 1e-9); }

struct Named {
  const char* name;
  Colour colour;
};
const Named kPalette[] = {{"background", palette::kBackground}, {"floor", palette::kFloorLight},
                          {"robot", palette::kRobot},           {"balloon", palette::kBalloon},
                          {"rod", palette::kRod},               {"head", palette::kHead},
                          {"torso", palette::kTorso},           {"limb", palette::kLimb},
                          {"path", palette::kPath}};

std::string nearestColour(const Image& img, int x, int y) {
  const auto p = img.at(x, y);
  const Eigen::Vector3d c = chroma(p[0], p[1], p[2]);
  const char* best = "";
  double best_d = 1e9;
  for (const Named& n : kPalette) {
    const double d = (chroma(n.colour[0], n.colour[1], n.colour[2]) - c).norm();
    if (d < best_d) best_d = d, best = n.name;
  }
  return best;
}

TEST(Render, BalloonsFrameIsDrawnAndObjectsLandOnTheirColours) {
  const Scenario& sc = balloons();
  PhysicsWorld world(sc);
  const std::array<std::uint8_t, 4> marker{255, 0, 255, 255};
  Renderer renderer(640, 480, marker);
  const SceneView view = viewOf(world);
  const Image& img = renderer.render(view);
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  std::size_t marked = 0, background = 0;
  const auto bg = [](float v) { return static_cast<int>(std::lround(v * 255.0f)); };
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.at(x, y);
      marked += p[0] == marker[0] && p[1] == marker[1] && p[2] == marker[2];
      background += std::abs(p[0] - bg(palette::kBackground[0])) <= 1 && std::abs(p[1] - bg(palette::kBackground[1])) <= 1 &&
                    std::abs(p[2] - bg(palette::kBackground[2])) <= 1;
    }
  }
  const std::size_t total = 640u * 480u;
  EXPECT_EQ(marked, 0u) << "pixels OpenGL never wrote";
  EXPECT_GT(background, total / 20) << "no sky: the camera sees only geometry?";
  EXPECT_LT(background, total * 3 / 4) << "hardly anything drawn";

  // The root frame's origin lies inside the torso's lowest box; the near balloon's centre in the balloon.
  const auto base = renderer.project(view.camera, Eigen::Vector3d::Zero());
  ASSERT_TRUE(base.has_value());
  const auto& obstacles = world.obstacles();
  const auto ball = renderer.project(view.camera, obstacles[sc.simulation.balloons[0].balloon].root_T_obstacle.translation());
  ASSERT_TRUE(ball.has_value());
  for (const auto& [where, expected] : {std::pair{*base, "robot"}, std::pair{*ball, "balloon"}}) {
    const int x = static_cast<int>(where.x()), y = static_cast<int>(where.y());
    ASSERT_TRUE(x >= 0 && x < 640 && y >= 0 && y < 480) << expected << " projects off the image";
    EXPECT_EQ(nearestColour(img, x, y), expected) << "at pixel (" << x << ", " << y << ")";
  }
}

// Both arms (scenarios/both_arms.yaml, tips right_gripper and left_gripper): a planned path
// is drawn as one line per gripper, and both arms are drawn where the simulation has them.
TEST(Render, BothArmsAreDrawnMovingWithAPathLinePerGripper) {
  const Scenario sc = loadScenario(test::sourcePath("scenarios/both_arms.yaml"));
  ASSERT_EQ(sc.scene.group->dof(), 14u);
  const std::vector<Eigen::VectorXd> plan = {sc.start, sc.goal.joints};
  const EndEffectorPaths paths = plannedPaths(sc, plan, 20);
  ASSERT_EQ(paths.size(), 2u);
  GroupKinematics fk(*sc.scene.robot, *sc.scene.group, sc.reference);
  for (std::size_t t = 0; t < 2; ++t) {
    const int tip = sc.scene.group->tipLinkIndices()[t];
    ASSERT_EQ(paths[t].size(), 21u);
    fk.setConfiguration(sc.start);
    EXPECT_LT((paths[t].front() - fk.rootTLink(tip).translation()).norm(), 1e-12) << "tip " << t;
    fk.setConfiguration(sc.goal.joints);
    EXPECT_LT((paths[t].back() - fk.rootTLink(tip).translation()).norm(), 1e-12) << "tip " << t;
    EXPECT_GT((paths[t].back() - paths[t].front()).norm(), 0.3) << "tip " << t;  // both grippers travel
  }
  EXPECT_TRUE(plannedPaths(sc, {}).empty());

  // The paths alone (no robot, no obstacles): each line's middle lands on the path colour.
  Renderer renderer(320, 240);
  PhysicsWorld world(sc);
  SceneView lines = viewOf(world);
  lines.robot = nullptr;
  lines.obstacles.clear();
  lines.paths = paths;
  const Image& img = renderer.render(lines);
  for (std::size_t t = 0; t < 2; ++t) {
    const auto at = renderer.project(lines.camera, paths[t][10]);
    ASSERT_TRUE(at.has_value());
    bool found = false;  // within a pixel of the projection (the line is 3 pixels wide)
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = static_cast<int>(at->x()) + dx, y = static_cast<int>(at->y()) + dy;
        if (x >= 0 && x < img.width && y >= 0 && y < img.height) found = found || nearestColour(img, x, y) == "path";
      }
    }
    EXPECT_TRUE(found) << "no path line at tip " << t << "'s path";
  }

  // The robot at the start and at the goal: each hand is drawn where it is, in the robot's
  // colour, and the picture changes at both hands.
  SceneView robot = viewOf(world);
  robot.obstacles.clear();
  std::array<Image, 2> frames;
  std::array<std::array<Eigen::Vector2d, 2>, 2> hands;  // [frame][arm]
  for (int k = 0; k < 2; ++k) {
    world.resetRobot(k == 0 ? sc.start : sc.goal.joints);
    robot.link_poses = world.linkPoses();
    frames[static_cast<std::size_t>(k)] = renderer.render(robot);
    for (int arm = 0; arm < 2; ++arm) {
      const int hand = sc.scene.robot->linkIndex(arm == 0 ? "right_hand" : "left_hand");
      const auto at = renderer.project(robot.camera, world.linkPoses()[static_cast<std::size_t>(hand)].translation());
      ASSERT_TRUE(at.has_value());
      hands[static_cast<std::size_t>(k)][static_cast<std::size_t>(arm)] = *at;
      EXPECT_EQ(nearestColour(frames[static_cast<std::size_t>(k)], static_cast<int>(at->x()), static_cast<int>(at->y())), "robot")
          << (arm == 0 ? "right" : "left") << " hand, frame " << k;
    }
  }
  for (int arm = 0; arm < 2; ++arm) {
    const Eigen::Vector2d& p = hands[0][static_cast<std::size_t>(arm)];
    EXPECT_NE(nearestColour(frames[1], static_cast<int>(p.x()), static_cast<int>(p.y())), "robot")
        << (arm == 0 ? "right" : "left") << " hand's start position still covered at the goal";
  }
}

TEST(Render, ClearanceColoursTheRobot) {
  const Scenario& sc = balloons();
  PhysicsWorld world(sc);
  Renderer renderer(320, 240);
  SceneView view = viewOf(world);
  const auto base = renderer.project(view.camera, Eigen::Vector3d::Zero());
  ASSERT_TRUE(base.has_value());
  const int x = static_cast<int>(base->x()), y = static_cast<int>(base->y());
  view.weighted_clearance = 0.0;  // contact: red
  auto p = renderer.render(view).at(x, y);
  EXPECT_GT(p[0], 2 * p[1]);
  EXPECT_GT(p[0], 2 * p[2]);
  view.weighted_clearance = 1.0;  // far: green
  p = renderer.render(view).at(x, y);
  EXPECT_GT(p[1], 2 * p[0]);
  EXPECT_GT(p[1], 2 * p[2]);
}

TEST(Render, PngRoundTrips) {
  const Scenario& sc = balloons();
  PhysicsWorld world(sc);
  Renderer renderer(64, 48);
  const Image& img = renderer.render(viewOf(world));
  const std::string path = (std::filesystem::temp_directory_path() / ("safeplan-render-" + std::to_string(::getpid()) + ".png")).string();
  writePng(path, img);
  png_image read;
  std::memset(&read, 0, sizeof read);
  read.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&read, path.c_str()));
  read.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(read));
  ASSERT_TRUE(png_image_finish_read(&read, nullptr, pixels.data(), 0, nullptr));
  std::filesystem::remove(path);
  EXPECT_EQ(read.width, 64u);
  EXPECT_EQ(read.height, 48u);
  ASSERT_EQ(pixels.size(), img.rgba.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    if (i % 4 == 3) continue;  // written as RGB
    ASSERT_EQ(pixels[i], img.rgba[i]) << "byte " << i;
  }
  EXPECT_THROW(writePng("/nonexistent-folder/x.png", img), InputError);
}

TEST(Render, AStillFrameIsSimulatedUpToItsTimeAndWritten) {
  const Scenario& sc = balloons();
  const std::string path = (std::filesystem::temp_directory_path() / ("safeplan-still-" + std::to_string(::getpid()) + ".png")).string();
  const double t = renderStill(sc, std::nullopt, StillOptions{0.1, 40, 30, true}, path);
  EXPECT_NEAR(t, 0.1, 0.5 / 240.0);  // the control step nearest the time asked for
  png_image read;
  std::memset(&read, 0, sizeof read);
  read.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&read, path.c_str()));
  png_image_free(&read);
  std::filesystem::remove(path);
  EXPECT_EQ(read.width, 40u);
  EXPECT_EQ(read.height, 30u);
  try {
    renderStill(sc, std::nullopt, StillOptions{0.0, 40, 30, false}, "/nonexistent-folder/x.png");
    ADD_FAILURE() << "wrote into a folder that does not exist";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent-folder/x.png");
    EXPECT_EQ(e.field(), "--out");
  }
}

}  // namespace
}  // namespace safeplan::sim
