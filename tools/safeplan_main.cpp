// safeplan: the command-line tool. A thin layer over the library: it parses arguments,
// calls the library and prints JSON. Exit status: 0 success, 2 bad input.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <limits>

#include "safeplan/clearance.hpp"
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

int runClearance(const std::string& scene_path, const std::string& from, const std::string& to, double epsilon,
                 const std::string& model_name) {
  const safeplan::Scene scene = safeplan::loadScene(scene_path);
  const auto& robot = *scene.robot;
  const auto qa_all = safeplan::modelConfiguration(robot, safeplan::parseJointAssignments(from, scene_path, "--from"), "--from");
  const auto qb_all = safeplan::modelConfiguration(robot, safeplan::parseJointAssignments(to, scene_path, "--to"), "--to");
  // Joints outside the group stay where --from puts them.
  for (Eigen::Index j = 0; j < qa_all.size(); ++j) {
    const bool in_group = scene.group->indexOf(robot.joints()[static_cast<std::size_t>(j)].name) >= 0;
    if (!in_group && qa_all[j] != qb_all[j]) {
      throw safeplan::InputError(scene_path, 0, "--to",
                                 "joint '" + robot.joints()[static_cast<std::size_t>(j)].name +
                                     "' is not in the group and must keep its --from value");
    }
  }
  if (!(epsilon > 0.0)) throw safeplan::InputError(scene_path, 0, "--epsilon", "expected a positive length in metres");
  safeplan::DistanceEngineOptions options;
  options.reference = qa_all;
  const safeplan::DistanceEngine engine(robot, *scene.group, scene.obstacles, scene.self_collision_exemptions, options);
  const auto model = model_name == "exact" ? safeplan::DistanceModel::Exact : safeplan::DistanceModel::Spheres;
  const safeplan::SegmentClearance clearance(engine, {epsilon, model});
  const auto ws = clearance.makeWorkspace();
  const Eigen::VectorXd qa = safeplan::groupConfiguration(*scene.group, qa_all);
  const Eigen::VectorXd qb = safeplan::groupConfiguration(*scene.group, qb_all);
  const safeplan::ClearanceResult r = clearance.evaluate(qa.data(), qb.data(), *ws);
  const bool self_free = clearance.selfCollisionFree(qa.data(), qb.data(), *ws);
  const auto& links = robot.links();
  json out = {{"model", safeplan::distanceModelName(model)},
              {"epsilon", epsilon},
              {"collision", r.collision || !self_free},
              {"obstacle_collision", r.collision},
              {"self_collision", !self_free},
              {"clearance", number(r.clearance)},
              {"weighted_clearance", number(r.weighted_clearance)},
              {"weight", r.weight},
              {"link", r.link_slot >= 0 ? json(links[static_cast<std::size_t>(engine.linkSlots()[static_cast<std::size_t>(r.link_slot)])].name) : json(nullptr)},
              {"obstacle", r.obstacle >= 0 ? json(engine.obstacles()[static_cast<std::size_t>(r.obstacle)].name) : json(nullptr)},
              {"evaluations", r.evaluations}};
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

  std::string c_scene, c_from, c_to, c_model = "spheres";
  double c_epsilon = 0.01;
  auto* clearance = app.add_subcommand("clearance", "continuous clearance of a straight joint-space segment, as JSON");
  clearance->add_option("scene", c_scene, "scene file (YAML)")->required();
  clearance->add_option("--from", c_from, "start joint values NAME=VALUE[,...]; others are 0")->required();
  clearance->add_option("--to", c_to, "end joint values NAME=VALUE[,...]; others are 0")->required();
  clearance->add_option("--epsilon", c_epsilon, "admissible error of the estimate [m] (default 0.01)");
  clearance->add_option("--model", c_model, "distance model")->check(CLI::IsMember({"spheres", "exact"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  try {
    if (*fk) return runFk(fk_urdf, fk_q);
    if (*distance) return runDistance(d_scene, d_q, d_model);
    if (*clearance) return runClearance(c_scene, c_from, c_to, c_epsilon, c_model);
  } catch (const safeplan::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitBadInput;
}
