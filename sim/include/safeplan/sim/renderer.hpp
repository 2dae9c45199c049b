#pragma once
// Off-screen rendering of the simulated scene (issue 5) with OSMesa (software OpenGL, no
// display, no X server): the floor, the robot's collision primitives, rods and balloons, the
// people part by part, the end-effector path of every tip of the group as a line (both arms:
// one per gripper; the executed one, executedPaths(), in the simulation's frames); the robot optionally coloured by its current weighted
// clearance. Camera and every position in the robot's root frame.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "safeplan/geometry/obstacle.hpp"
#include "safeplan/model/robot_model.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/time_parameterization.hpp"

namespace safeplan::sim {

class PhysicsWorld;

/// An RGB colour, components in [0, 1].
using Colour = std::array<float, 3>;

/// The fixed palette (a test finds objects on the image by these).
namespace palette {
inline constexpr Colour kBackground{0.86f, 0.90f, 0.95f};
inline constexpr Colour kFloorLight{0.62f, 0.62f, 0.60f};
inline constexpr Colour kFloorDark{0.52f, 0.52f, 0.50f};
inline constexpr Colour kRobot{0.20f, 0.32f, 0.78f};
inline constexpr Colour kBalloon{0.92f, 0.12f, 0.12f};
inline constexpr Colour kRod{0.45f, 0.32f, 0.18f};
inline constexpr Colour kObject{0.75f, 0.62f, 0.38f};
inline constexpr Colour kHead{0.93f, 0.74f, 0.58f};
inline constexpr Colour kTorso{0.20f, 0.62f, 0.32f};
inline constexpr Colour kLimb{0.38f, 0.38f, 0.45f};
inline constexpr Colour kPath{1.00f, 0.55f, 0.00f};
}  // namespace palette

/// Red at contact (weighted clearance <= 0) through yellow to green at `full` metres and beyond.
Colour clearanceColour(double weighted_clearance, double full = 0.3);

/// An 8-bit RGBA image, rows from the top.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  std::array<std::uint8_t, 4> at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
    return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
  }
};

/// The palette colour of an obstacle of `category` (objects, and people part by part).
Colour categoryColour(ObstacleCategory category);

/// An obstacle and the colour it is drawn in: its category's, or a balloon's or a rod's (the
/// planner sees those as objects; the picture tells them apart).
struct DrawnObstacle {
  Obstacle obstacle;
  Colour colour = palette::kObject;
};

/// Planned end-effector paths (root frame), one polyline per tip of the group, in the
/// group's tip order (JointGroup::tipLinks()).
using EndEffectorPaths = std::vector<std::vector<Eigen::Vector3d>>;

/// What to draw.
struct SceneView {
  const RobotModel* robot = nullptr;
  std::vector<Eigen::Isometry3d> link_poses;  ///< every URDF link, root frame
  std::vector<DrawnObstacle> obstacles;       ///< objects, balloons, rods, people's parts
  double floor_z = -0.92;
  EndEffectorPaths paths;                     ///< end-effector paths, each a line
  std::optional<double> weighted_clearance;   ///< set: the robot is coloured by it
  Camera camera;
};

/// The scene of a simulation as it is now (no path, robot in its own colour).
SceneView viewOf(const PhysicsWorld& world);

/// Every tip's path (root frame) along the straight joint-space segments of `path`,
/// `samples` points per segment, one polyline per tip in the group's tip order (both arms:
/// both grippers'): a plan's polyline as the grippers see it. An empty `path` gives no
/// polyline.
EndEffectorPaths plannedPaths(const Scenario& scenario, const std::vector<Eigen::VectorXd>& path, int samples = 20);

/// Every tip's path (root frame) along the trajectory the motors are commanded to follow,
/// sampled every `dt` seconds (at most 5000 points, and its end): with blends, the curve the
/// arm executes rather than the plan's polyline (issue 14).
EndEffectorPaths executedPaths(const Scenario& scenario, const JointTrajectory& trajectory, double dt = 0.01);

class Renderer {
 public:
  /// Throws std::runtime_error when OSMesa cannot make a context. `marker`: the colour the
  /// buffer is filled with before each frame, so that a frame GL never drew is recognisable.
  Renderer(int width, int height, std::array<std::uint8_t, 4> marker = {255, 0, 255, 255});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  const Image& render(const SceneView& view);

  /// Where a root-frame point lands on the image (pixel x to the right, y down, from the top
  /// left corner), with the same camera model as render(); nullopt behind the camera.
  std::optional<Eigen::Vector2d> project(const Camera& camera, const Eigen::Vector3d& point) const;

 private:
  struct Impl;
  int width_, height_;
  std::array<std::uint8_t, 4> marker_;
  Image image_;
  std::unique_ptr<Impl> impl_;
};

/// Writes the image as an RGB PNG through a temporary file and a rename. Throws InputError
/// naming the file and `field` (the option or setting that gave the path) when it cannot.
void writePng(const std::string& path, const Image& image, const std::string& field = "");

}  // namespace safeplan::sim
