#include "safeplan/scenario/scene.hpp"

#include <filesystem>
#include <map>
#include <mutex>
#include <tuple>

#include "scene_parsing.hpp"
#include "safeplan/base/yaml_reader.hpp"
#include "safeplan/geometry/rpy.hpp"
#include "safeplan/base/error.hpp"

namespace safeplan {

Eigen::Isometry3d readPose(const yaml::Field& item) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = item.at("position").asVector3();
  if (item.has("rpy") && item.has("quaternion")) {
    item.at("quaternion").fail("give either rpy or quaternion, not both");
  }
  if (item.has("rpy")) {
    pose.linear() = rotationFromRpy(item.at("rpy").asVector3());
  } else if (item.has("quaternion")) {
    const yaml::Field f = item.at("quaternion");
    const auto v = f.asDoubles(4);
    Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
    const double n = q.norm();
    if (std::abs(n - 1.0) > 1e-6) f.fail("quaternion [x, y, z, w] must have unit norm (norm is " + numberText(n) + ")");
    pose.linear() = q.normalized().toRotationMatrix();
  }
  return pose;
}

double readPositive(const yaml::Field& f) {
  const double v = f.asDouble();
  if (!(v > 0.0)) f.fail("expected a positive length in metres, found " + numberText(v));
  return v;
}

Obstacle readObstacle(const yaml::Field& item) {
  item.requireMap({"name", "category", "shape", "size", "radius", "length", "position", "rpy", "quaternion", "weight"});
  Obstacle o;
  o.name = item.at("name").asString();
  const yaml::Field cat = item.at("category");
  const auto category = categoryFromName(cat.asString());
  if (!category) cat.fail("unknown category '" + cat.asString() + "' (expected object, limb, torso or head)");
  o.category = *category;
  o.weight = defaultWeight(o.category);
  if (item.has("weight")) {
    const yaml::Field w = item.at("weight");
    o.weight = w.asDouble();
    if (!(o.weight > 0.0 && o.weight <= 1.0)) w.fail("weight must be in (0, 1]");
  }
  const yaml::Field shape = item.at("shape");
  const std::string type = shape.asString();
  auto forbid = [&](const char* key) {
    if (item.has(key)) item.at(key).fail(std::string("not used by shape '") + type + "'");
  };
  if (type == "box") {
    const yaml::Field size = item.at("size");
    const auto v = size.asDoubles(3);
    for (double x : v)
      if (!(x > 0.0)) size.fail("box sizes must be positive lengths in metres");
    o.shape = Shape::box(Eigen::Vector3d(v[0], v[1], v[2]));
    forbid("radius");
    forbid("length");
  } else if (type == "sphere") {
    o.shape = Shape::sphere(readPositive(item.at("radius")));
    forbid("size");
    forbid("length");
  } else if (type == "cylinder") {
    o.shape = Shape::cylinder(readPositive(item.at("radius")), readPositive(item.at("length")));
    forbid("size");
  } else if (type == "capsule") {
    o.shape = Shape::capsule(readPositive(item.at("radius")), readPositive(item.at("length")));
    forbid("size");
  } else {
    shape.fail("unknown shape '" + type + "' (expected box, sphere, cylinder or capsule)");
  }
  o.root_T_obstacle = readPose(item);
  return o;
}

namespace {

// A URDF's robot model and self-collision exemptions, read once per process and again when
// either file changes: a batch loads the same robot for every one of its runs, and parsing
// the URDF and the exemptions file was most of a run's loading time (issue 11).
struct RobotFiles {
  std::shared_ptr<const RobotModel> model;
  std::vector<SelfCollisionExemption> exemptions;
};

// What identifies a file's content well enough here: its size and modification time.
std::tuple<std::uintmax_t, std::filesystem::file_time_type> fileStamp(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  const auto time = std::filesystem::last_write_time(path, ec);
  return {ec ? 0 : size, ec ? std::filesystem::file_time_type{} : time};
}

RobotFiles robotFiles(const std::string& urdf_path) {
  using Stamp = std::tuple<std::uintmax_t, std::filesystem::file_time_type>;
  struct Entry {
    Stamp urdf, exemptions;
    RobotFiles files;
  };
  static std::mutex mutex;
  static std::map<std::string, Entry> cache;
  const std::string exemption_path = defaultExemptionPath(urdf_path);
  std::error_code ec;  // the throwing overloads let a path too long for the system escape (fuzzing)
  const bool has_exemptions = std::filesystem::exists(exemption_path, ec);
  const Stamp urdf_stamp = fileStamp(urdf_path);
  const Stamp exemption_stamp = has_exemptions ? fileStamp(exemption_path) : Stamp{};
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(urdf_path);
    if (it != cache.end() && it->second.urdf == urdf_stamp && it->second.exemptions == exemption_stamp) {
      return it->second.files;
    }
  }
  // Read outside the lock; an InputError (a bad file) leaves the cache as it was.
  RobotFiles files;
  auto model = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(urdf_path));
  files.exemptions = has_exemptions ? loadSelfCollisionExemptions(exemption_path, *model) : adjacentLinkExemptions(*model);
  files.model = std::move(model);
  const std::lock_guard<std::mutex> lock(mutex);
  cache[urdf_path] = Entry{urdf_stamp, exemption_stamp, files};
  return files;
}

}  // namespace

void readRobot(const yaml::Field& robot, Scene& scene) {
  robot.requireMap({"urdf", "base", "tips"});
  const yaml::Field urdf = robot.at("urdf");
  const std::filesystem::path urdf_rel(urdf.asString());
  const std::filesystem::path urdf_path =
      urdf_rel.is_absolute() ? urdf_rel : std::filesystem::path(scene.source).parent_path() / urdf_rel;
  std::error_code ec;  // the throwing overload lets a path too long for the system escape (fuzzing)
  if (!std::filesystem::exists(urdf_path, ec)) {
    urdf.fail("URDF file '" + urdf_path.string() + "' does not exist" + (ec ? " (" + ec.message() + ")" : std::string()));
  }
  scene.urdf_path = urdf_path.lexically_normal().string();
  const RobotFiles files = robotFiles(scene.urdf_path);
  const std::shared_ptr<const RobotModel>& model = files.model;

  const yaml::Field base = robot.at("base");
  const yaml::Field tips = robot.at("tips");
  const std::string base_name = base.asString();
  if (model->linkIndex(base_name) < 0) base.fail("link '" + base_name + "' is not in " + scene.urdf_path);
  const auto tip_names = tips.asStrings();
  if (tip_names.empty()) tips.fail("expected at least one tip link");
  for (std::size_t i = 0; i < tip_names.size(); ++i) {
    if (model->linkIndex(tip_names[i]) < 0) tips.at(i).fail("link '" + tip_names[i] + "' is not in " + scene.urdf_path);
    // A tip twice would count its end effector twice in awareness (issue 13, item 20).
    for (std::size_t k = 0; k < i; ++k) {
      if (tip_names[k] == tip_names[i]) tips.at(i).fail("tip '" + tip_names[i] + "' is given twice");
    }
  }
  try {
    scene.group = std::make_shared<JointGroup>(*model, base_name, tip_names);
  } catch (const std::invalid_argument& e) {
    tips.fail(e.what());
  }
  if (scene.group->dof() == 0) tips.fail("no movable joint between the base and the tips");

  scene.self_collision_exemptions = files.exemptions;
  scene.robot = model;
}

std::vector<Obstacle> readObstacles(const yaml::Field& list, std::vector<Obstacle> known) {
  std::vector<Obstacle> out;
  if (list.node.IsNull()) return out;
  list.requireSequence();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const yaml::Field item = list.at(i);
    Obstacle o = readObstacle(item);
    for (const auto* group : {&known, &out}) {
      for (const Obstacle& other : *group) {
        if (other.name == o.name) item.at("name").fail("duplicate obstacle name '" + o.name + "'");
      }
    }
    out.push_back(std::move(o));
  }
  return out;
}

Scene loadScene(const std::string& path) {
  const yaml::Field root = yaml::loadFile(path);
  root.requireMap({"robot", "obstacles"});
  Scene scene;
  scene.source = path;

  readRobot(root.at("robot"), scene);
  if (root.has("obstacles")) scene.obstacles = readObstacles(root.at("obstacles"));
  return scene;
}

}  // namespace safeplan
