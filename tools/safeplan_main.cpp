// safeplan: the command-line tool. A thin layer over the library: it parses arguments,
// calls the library and prints JSON. Exit status: 0 success, 2 bad input.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <limits>

#include "safeplan/configuration.hpp"
#include "safeplan/distance_engine.hpp"
#include "safeplan/error.hpp"
#include "safeplan/robot_model.hpp"
#include "safeplan/scene.hpp"

namespace {

constexpr int kExitBadInput = 2;

using nlohmann::json;

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// Quaternion [x, y, z, w] with w >= 0 (the sign convention of the Baxter facts sheet).
json quat(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return json::array({q.x(), q.y(), q.z(), q.w()});
}

// Infinite distances (no obstacle) are written as null: JSON has no infinity.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

int runFk(const std::string& urdf, const std::string& q_text) {
  const auto model = safeplan::RobotModel::fromUrdfFile(urdf);
  const auto values = safeplan::modelConfiguration(model, safeplan::parseJointAssignments(q_text, urdf, "--q"), "--q");
  std::vector<Eigen::Isometry3d> poses;
  model.computeLinkPoses(values, poses);
  json links = json::object();
  for (std::size_t i = 0; i < model.links().size(); ++i) {
    links[model.links()[i].name] = {{"position", vec3(poses[i].translation())}, {"quaternion", quat(poses[i].linear())}};
  }
  std::cout << json{{"frame", model.rootLink()}, {"links", links}}.dump(2) << "\n";
  return 0;
}

int runDistance(const std::string& scene_path, const std::string& q_text, const std::string& model_name) {
  const safeplan::Scene scene = safeplan::loadScene(scene_path);
  const auto values =
      safeplan::modelConfiguration(*scene.robot, safeplan::parseJointAssignments(q_text, scene_path, "--q"), "--q");
  safeplan::DistanceEngineOptions options;
  options.reference = values;  // joints outside the group keep the values given
  const safeplan::DistanceEngine engine(*scene.robot, *scene.group, scene.obstacles, scene.self_collision_exemptions,
                                        options);
  const auto ws = engine.makeWorkspace();
  safeplan::DistanceReport report;
  const Eigen::VectorXd q = safeplan::groupConfiguration(*scene.group, values);
  const auto model = model_name == "exact" ? safeplan::DistanceModel::Exact : safeplan::DistanceModel::Spheres;
  engine.evaluate(q.data(), model, *ws, report);

  const auto& links = scene.robot->links();
  json pairs = json::array();
  for (std::size_t s = 0; s < engine.linkSlots().size(); ++s) {
    for (std::size_t o = 0; o < engine.obstacles().size(); ++o) {
      pairs.push_back({{"link", links[static_cast<std::size_t>(engine.linkSlots()[s])].name},
                       {"obstacle", engine.obstacles()[o].name},
                       {"distance", report.distance(s, o)},
                       {"in_collision", report.distance(s, o) <= 0.0}});
    }
  }
  json closest = nullptr;
  if (report.closest_link_slot >= 0) {
    closest = {{"link", links[static_cast<std::size_t>(engine.linkSlots()[static_cast<std::size_t>(report.closest_link_slot)])].name},
               {"obstacle", engine.obstacles()[static_cast<std::size_t>(report.closest_obstacle)].name}};
  }
  json out = {{"model", safeplan::distanceModelName(model)},
              {"min_distance", number(report.min_distance)},
              {"closest", closest},
              {"pairs", pairs},
              {"self_collision", report.self_collision},
              {"in_collision", report.in_collision}};
  if (report.self_collision) {
    out["self_collision_pair"] = {links[static_cast<std::size_t>(report.self_collision_pair.first)].name,
                                  links[static_cast<std::size_t>(report.self_collision_pair.second)].name};
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"safeplan: safe motion planning for collaborative robots"};
  app.require_subcommand(1);

  std::string fk_urdf, fk_q;
  auto* fk = app.add_subcommand("fk", "forward kinematics of every link of a URDF, as JSON");
  fk->add_option("urdf", fk_urdf, "URDF file")->required();
  fk->add_option("--q", fk_q, "joint values NAME=VALUE[,NAME=VALUE...] (rad or m); others are 0");

  std::string d_scene, d_q, d_model = "spheres";
  auto* distance = app.add_subcommand("distance", "link-obstacle distances and self-collision, as JSON");
  distance->add_option("scene", d_scene, "scene file (YAML)")->required();
  distance->add_option("--q", d_q, "joint values NAME=VALUE[,NAME=VALUE...]; others are 0");
  distance->add_option("--model", d_model, "distance model")->check(CLI::IsMember({"spheres", "exact"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  try {
    if (*fk) return runFk(fk_urdf, fk_q);
    if (*distance) return runDistance(d_scene, d_q, d_model);
  } catch (const safeplan::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitBadInput;
}
