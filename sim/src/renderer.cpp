#include "safeplan/sim/renderer.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glu.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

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

void setColour(const Colour& c) { glColor3f(c[0], c[1], c[2]); }

void drawBox(const Eigen::Vector3d& size) {
  const double x = 0.5 * size.x(), y = 0.5 * size.y(), z = 0.5 * size.z();
  glBegin(GL_QUADS);
  glNormal3d(1, 0, 0);
  glVertex3d(x, -y, -z), glVertex3d(x, y, -z), glVertex3d(x, y, z), glVertex3d(x, -y, z);
  glNormal3d(-1, 0, 0);
  glVertex3d(-x, -y, -z), glVertex3d(-x, -y, z), glVertex3d(-x, y, z), glVertex3d(-x, y, -z);
  glNormal3d(0, 1, 0);
  glVertex3d(-x, y, -z), glVertex3d(-x, y, z), glVertex3d(x, y, z), glVertex3d(x, y, -z);
  glNormal3d(0, -1, 0);
  glVertex3d(-x, -y, -z), glVertex3d(x, -y, -z), glVertex3d(x, -y, z), glVertex3d(-x, -y, z);
  glNormal3d(0, 0, 1);
  glVertex3d(-x, -y, z), glVertex3d(x, -y, z), glVertex3d(x, y, z), glVertex3d(-x, y, z);
  glNormal3d(0, 0, -1);
  glVertex3d(-x, -y, -z), glVertex3d(-x, y, -z), glVertex3d(x, y, -z), glVertex3d(x, -y, -z);
  glEnd();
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

std::vector<Eigen::Vector3d> plannedPath(const Scenario& sc, const std::vector<Eigen::VectorXd>& path, int samples) {
  GroupKinematics fk(*sc.scene.robot, *sc.scene.group, sc.reference);
  const int tip = sc.scene.group->tipLinkIndices().front();
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const int n = i + 1 < path.size() ? samples : 1;
    for (int k = 0; k < n; ++k) {
      const Eigen::VectorXd q = i + 1 < path.size() ? Eigen::VectorXd(path[i] + (path[i + 1] - path[i]) * (double(k) / n)) : path[i];
      fk.setConfiguration(q);
      out.push_back(fk.rootTLink(tip).translation());
    }
  }
  return out;
}

struct Renderer::Impl {
  OSMesaContext context = nullptr;
  GLUquadric* quadric = nullptr;

  void drawShape(const Shape& s) {
    switch (s.type) {
      case ShapeType::Box: drawBox(s.size); break;
      case ShapeType::Sphere: gluSphere(quadric, s.radius, 24, 16); break;
      case ShapeType::Cylinder:
      case ShapeType::Capsule: {
        glPushMatrix();
        glTranslated(0, 0, -0.5 * s.length);
        gluCylinder(quadric, s.radius, s.radius, s.length, 24, 1);
        if (s.type == ShapeType::Cylinder) {
          glPushMatrix();
          glRotated(180, 1, 0, 0);  // the bottom cap faces -z
          gluDisk(quadric, 0, s.radius, 24, 1);
          glPopMatrix();
          glTranslated(0, 0, s.length);
          gluDisk(quadric, 0, s.radius, 24, 1);
        } else {
          gluSphere(quadric, s.radius, 24, 12);
          glTranslated(0, 0, s.length);
          gluSphere(quadric, s.radius, 24, 12);
        }
        glPopMatrix();
        break;
      }
    }
  }
  void drawAt(const Eigen::Isometry3d& root_T_shape, const Shape& s) {
    glPushMatrix();
    const Eigen::Matrix4d m = root_T_shape.matrix();  // column-major, as OpenGL wants
    glMultMatrixd(m.data());
    drawShape(s);
    glPopMatrix();
  }
};

Renderer::Renderer(int width, int height, std::array<std::uint8_t, 4> marker)
    : width_(width), height_(height), marker_(marker), impl_(std::make_unique<Impl>()) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192) throw std::invalid_argument("image size out of range");
  image_.width = width;
  image_.height = height;
  image_.rgba.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!impl_->context) throw std::runtime_error("OSMesa: cannot create an off-screen OpenGL context");
  if (!OSMesaMakeCurrent(impl_->context, image_.rgba.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(impl_->context);
    throw std::runtime_error("OSMesa: cannot bind the image buffer");
  }
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 at the top, as PNG stores them
  impl_->quadric = gluNewQuadric();
  gluQuadricNormals(impl_->quadric, GLU_SMOOTH);
}

Renderer::~Renderer() {
  if (impl_->quadric) gluDeleteQuadric(impl_->quadric);
  if (impl_->context) OSMesaDestroyContext(impl_->context);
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
  OSMesaMakeCurrent(impl_->context, image_.rgba.data(), GL_UNSIGNED_BYTE, width_, height_);
  glViewport(0, 0, width_, height_);
  glClearColor(palette::kBackground[0], palette::kBackground[1], palette::kBackground[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  gluPerspective(view.camera.fov * 180.0 / std::numbers::pi, static_cast<double>(width_) / height_, kNear, kFar);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  const ViewAxes axes = axesOf(view.camera);
  const Eigen::Vector3d up = axes.u;
  gluLookAt(view.camera.position.x(), view.camera.position.y(), view.camera.position.z(), view.camera.target.x(),
            view.camera.target.y(), view.camera.target.z(), up.x(), up.y(), up.z());

  // Light: white, ambient 0.4 and diffuse 0.6 from above and behind the camera; no specular,
  // so every surface keeps its colour's hue (only its brightness changes).
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_NORMALIZE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  const GLfloat ambient[] = {0.4f, 0.4f, 0.4f, 1.0f}, diffuse[] = {0.6f, 0.6f, 0.6f, 1.0f}, none[] = {0, 0, 0, 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_AMBIENT, none);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, none);
  const Eigen::Vector3d light = (-axes.f + 2.0 * Eigen::Vector3d::UnitZ()).normalized();
  const GLfloat light_dir[] = {static_cast<GLfloat>(light.x()), static_cast<GLfloat>(light.y()), static_cast<GLfloat>(light.z()), 0.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);

  // Floor: half-metre tiles around the robot.
  glNormal3d(0, 0, 1);
  glBegin(GL_QUADS);
  const double tile = 0.5;
  for (int i = -8; i < 8; ++i) {
    for (int j = -8; j < 8; ++j) {
      setColour(((i + j) & 1) ? palette::kFloorDark : palette::kFloorLight);
      const double x = i * tile, y = j * tile;
      glVertex3d(x, y, view.floor_z), glVertex3d(x + tile, y, view.floor_z);
      glVertex3d(x + tile, y + tile, view.floor_z), glVertex3d(x, y + tile, view.floor_z);
    }
  }
  glEnd();

  if (view.robot) {
    setColour(view.weighted_clearance ? clearanceColour(*view.weighted_clearance) : palette::kRobot);
    const auto& links = view.robot->links();
    for (std::size_t l = 0; l < links.size() && l < view.link_poses.size(); ++l) {
      for (const CollisionPrimitive& p : links[l].collisions) impl_->drawAt(view.link_poses[l] * p.link_T_shape, p.shape);
    }
  }
  for (const DrawnObstacle& d : view.obstacles) {
    setColour(d.colour);
    impl_->drawAt(d.obstacle.root_T_obstacle, d.obstacle.shape);
  }
  if (view.path.size() >= 2) {
    glDisable(GL_LIGHTING);
    glLineWidth(3.0f);
    setColour(palette::kPath);
    glBegin(GL_LINE_STRIP);
    for (const Eigen::Vector3d& p : view.path) glVertex3d(p.x(), p.y(), p.z());
    glEnd();
    glEnable(GL_LIGHTING);
  }
  glFinish();
  return image_;
}

}  // namespace safeplan::sim
