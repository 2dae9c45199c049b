// The Renderer's scene side: what to draw, as plain shapes with poses and colours. The OpenGL
// side (OSMesa) is the module osmesa_module.cpp, loaded when the first Renderer is made
// (render_module.hpp says why).
#include "safeplan/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "render_module.hpp"
#include "safeplan/geometry/convex_polytope.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/sim/physics_world.hpp"

namespace safeplan::sim {
namespace {

constexpr double kNear = 0.05, kFar = 50.0;  // [m] clipping planes

// The camera's view axes, as gluLookAt builds them: forward f, right s, up u.
struct ViewAxes {
  Eigen::Vector3d f, s, u;
};
ViewAxes axesOf(const Camera& c) {
  ViewAxes a;
  a.f = (c.target - c.position).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (std::abs(a.f.dot(up)) > 0.999) up = Eigen::Vector3d::UnitX();  // looking straight up or down
  a.s = a.f.cross(up).normalized();
  a.u = a.s.cross(a.f);
  return a;
}

void copy3(float out[3], const Colour& c) { std::copy(c.begin(), c.end(), out); }
void copy3(double out[3], const Eigen::Vector3d& v) { out[0] = v.x(), out[1] = v.y(), out[2] = v.z(); }

// A shape for the module. A convex polytope's triangles are appended to `triangles` (the
// frame's pool, SafeplanGlFrame::triangle_xyz) as their corners, in the shape's frame.
SafeplanGlShape glShape(const Eigen::Isometry3d& root_T_shape, const Shape& shape, const Colour& colour,
                        std::vector<double>& triangles) {
  SafeplanGlShape g{};
  const Eigen::Matrix4d m = root_T_shape.matrix();  // column-major, as OpenGL wants
  std::copy(m.data(), m.data() + 16, g.root_T_shape);
  copy3(g.colour, colour);
  switch (shape.type) {
    case ShapeType::Box: g.type = kSafeplanGlBox; break;
    case ShapeType::Sphere: g.type = kSafeplanGlSphere; break;
    case ShapeType::Cylinder: g.type = kSafeplanGlCylinder; break;
    case ShapeType::Capsule: g.type = kSafeplanGlCapsule; break;
    case ShapeType::Convex: {
      g.type = kSafeplanGlConvex;
      g.first_triangle = triangles.size() / 9;
      const auto& v = shape.polytope->vertices();
      for (const std::array<int, 3>& t : shape.polytope->triangles()) {
        for (const int i : t) {
          const Eigen::Vector3d& p = v[static_cast<std::size_t>(i)];
          triangles.insert(triangles.end(), {p.x(), p.y(), p.z()});
        }
      }
      g.triangle_count = shape.polytope->triangles().size();
      break;
    }
  }
  copy3(g.size, shape.size);
  g.radius = shape.radius;
  g.length = shape.length;
  return g;
}

}  // namespace

Colour clearanceColour(double d, double full) {
  const Colour red{0.90f, 0.10f, 0.10f}, yellow{0.95f, 0.85f, 0.10f}, green{0.10f, 0.75f, 0.20f};
  const double x = std::clamp(d / full, 0.0, 1.0);
  const auto mix = [](const Colour& a, const Colour& b, double t) {
    return Colour{static_cast<float>(a[0] + (b[0] - a[0]) * t), static_cast<float>(a[1] + (b[1] - a[1]) * t),
                  static_cast<float>(a[2] + (b[2] - a[2]) * t)};
  };
  return x < 0.5 ? mix(red, yellow, 2 * x) : mix(yellow, green, 2 * x - 1);
}

Colour categoryColour(ObstacleCategory category) {
  switch (category) {
    case ObstacleCategory::HumanHead: return palette::kHead;
    case ObstacleCategory::HumanTorso: return palette::kTorso;
    case ObstacleCategory::HumanLimb: return palette::kLimb;
    case ObstacleCategory::Object: break;
  }
  return palette::kObject;
}

SceneView viewOf(const PhysicsWorld& world) {
  const Scenario& sc = world.scenario();
  SceneView v;
  v.robot = sc.scene.robot.get();
  v.link_poses = world.linkPoses();
  v.obstacles.reserve(world.obstacles().size());
  for (const Obstacle& o : world.obstacles()) v.obstacles.push_back({o, categoryColour(o.category)});
  for (const BalloonSpec& b : sc.simulation.balloons) {
    v.obstacles[b.balloon].colour = palette::kBalloon;  // the objects come first in obstacles(), same indices
    v.obstacles[b.rod].colour = palette::kRod;
  }
  v.floor_z = sc.floor_z;
  v.camera = sc.simulation.camera;
  return v;
}

namespace {

// Every tip's position (root frame) at each of `configurations`, one polyline per tip.
EndEffectorPaths tipPaths(const Scenario& sc, const std::vector<Eigen::VectorXd>& configurations) {
  GroupKinematics fk(*sc.scene.robot, *sc.scene.group, sc.reference);
  const std::vector<int>& tips = sc.scene.group->tipLinkIndices();
  EndEffectorPaths out;
  if (configurations.empty()) return out;
  out.resize(tips.size());
  for (const Eigen::VectorXd& q : configurations) {
    fk.setConfiguration(q);
    for (std::size_t t = 0; t < tips.size(); ++t) out[t].push_back(fk.rootTLink(tips[t]).translation());
  }
  return out;
}

}  // namespace

EndEffectorPaths plannedPaths(const Scenario& sc, const std::vector<Eigen::VectorXd>& path, int samples) {
  std::vector<Eigen::VectorXd> configurations;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    for (int k = 0; k < samples; ++k) configurations.push_back(path[i] + (path[i + 1] - path[i]) * (double(k) / samples));
  }
  if (!path.empty()) configurations.push_back(path.back());
  return tipPaths(sc, configurations);
}

EndEffectorPaths executedPaths(const Scenario& sc, const JointTrajectory& trajectory, double dt) {
  const double duration = trajectory.duration();
  const double steps = dt > 0.0 ? std::clamp(std::ceil(duration / dt), 1.0, 5000.0) : 1.0;
  const auto n = static_cast<int>(steps);
  std::vector<Eigen::VectorXd> configurations;
  for (int k = 0; k <= n; ++k) configurations.push_back(trajectory.at(duration * k / n).position);
  return tipPaths(sc, configurations);
}

struct Renderer::Impl {
  const SafeplanRenderModule* module = nullptr;
  void* context = nullptr;
  std::vector<SafeplanGlShape> shapes;  // kept from frame to frame: no allocation per frame
  std::vector<double> triangles;        // the convex shapes' (SafeplanGlFrame::triangle_xyz)
  std::vector<double> path;
  std::vector<std::size_t> strip_points;  // points of each path strip
};

Renderer::Renderer(int width, int height, std::array<std::uint8_t, 4> marker)
    : width_(width), height_(height), marker_(marker), impl_(std::make_unique<Impl>()) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192) throw std::invalid_argument("image size out of range");
  image_.width = width;
  image_.height = height;
  image_.rgba.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  impl_->module = &loadRenderModule();
  char error[256] = "";
  impl_->context = impl_->module->create(width, height, image_.rgba.data(), error, sizeof error);
  if (!impl_->context) throw std::runtime_error(error);
}

Renderer::~Renderer() {
  if (impl_->context) impl_->module->destroy(impl_->context);
}

std::optional<Eigen::Vector2d> Renderer::project(const Camera& camera, const Eigen::Vector3d& p) const {
  const ViewAxes a = axesOf(camera);
  const Eigen::Vector3d d = p - camera.position;
  const double depth = a.f.dot(d);  // along the view direction
  if (depth <= kNear) return std::nullopt;
  const double focal = 1.0 / std::tan(0.5 * camera.fov);
  const double aspect = static_cast<double>(width_) / height_;
  const double ndc_x = focal / aspect * a.s.dot(d) / depth;
  const double ndc_y = focal * a.u.dot(d) / depth;
  return Eigen::Vector2d((ndc_x + 1.0) * 0.5 * width_, (1.0 - ndc_y) * 0.5 * height_);
}

const Image& Renderer::render(const SceneView& view) {
  for (std::size_t i = 0; i < image_.rgba.size(); i += 4) std::copy(marker_.begin(), marker_.end(), image_.rgba.begin() + static_cast<std::ptrdiff_t>(i));
  Impl& im = *impl_;
  im.shapes.clear();
  im.triangles.clear();
  if (view.robot) {
    const Colour robot = view.weighted_clearance ? clearanceColour(*view.weighted_clearance) : palette::kRobot;
    const auto& links = view.robot->links();
    for (std::size_t l = 0; l < links.size() && l < view.link_poses.size(); ++l) {
      for (const CollisionPrimitive& p : links[l].collisions) im.shapes.push_back(glShape(view.link_poses[l] * p.link_T_shape, p.shape, robot, im.triangles));
    }
  }
  for (const DrawnObstacle& d : view.obstacles) im.shapes.push_back(glShape(d.obstacle.root_T_obstacle, d.obstacle.shape, d.colour, im.triangles));
  im.path.clear();
  im.strip_points.clear();
  for (const std::vector<Eigen::Vector3d>& strip : view.paths) {
    for (const Eigen::Vector3d& p : strip) im.path.insert(im.path.end(), {p.x(), p.y(), p.z()});
    im.strip_points.push_back(strip.size());
  }

  SafeplanGlFrame f{};
  f.shapes = im.shapes.data();
  f.shape_count = im.shapes.size();
  f.triangle_xyz = im.triangles.data();
  f.triangle_count = im.triangles.size() / 9;
  f.path_xyz = im.path.data();
  f.path_points = im.path.size() / 3;
  f.path_strip_points = im.strip_points.data();
  f.path_strips = im.strip_points.size();
  copy3(f.path_colour, palette::kPath);
  copy3(f.background, palette::kBackground);
  copy3(f.floor_light, palette::kFloorLight);
  copy3(f.floor_dark, palette::kFloorDark);
  f.floor_z = view.floor_z;
  const ViewAxes axes = axesOf(view.camera);
  copy3(f.camera_position, view.camera.position);
  copy3(f.camera_target, view.camera.target);
  copy3(f.camera_up, axes.u);
  // The light comes from above and behind the camera.
  copy3(f.light_direction, (-axes.f + 2.0 * Eigen::Vector3d::UnitZ()).normalized());
  f.fov_degrees = view.camera.fov * 180.0 / std::numbers::pi;
  f.near_plane = kNear;
  f.far_plane = kFar;
  char error[256] = "";
  if (!im.module->render(im.context, &f, image_.rgba.data(), error, sizeof error)) throw std::runtime_error(error);
  return image_;
}

}  // namespace safeplan::sim
