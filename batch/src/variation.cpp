#include "safeplan/batch/variation.hpp"

#include <filesystem>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace safeplan::batch {
namespace {

// SplitMix64: a small generator whose sequence is the same on every platform and standard
// library (std::uniform_real_distribution is not), seeded from the sample's seed. A
// constant separates this stream from the planner's, which is seeded with the same number.
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : state_(seed ^ 0x5afe9a11ba1100e5ull) {}
  double uniform(double lo, double hi) {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    const double u = static_cast<double>(z >> 11) * 0x1.0p-53;  // [0, 1)
    return lo + (hi - lo) * u;
  }
  Eigen::VectorXd sample(const Draw& d) {
    Eigen::VectorXd v(d.lo.size());
    for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = uniform(d.lo[i], d.hi[i]);
    return v;
  }

 private:
  std::uint64_t state_;
};

std::vector<double> numbers(const YAML::Node& n, std::size_t size, const std::vector<double>& fallback) {
  if (!n) return fallback;
  std::vector<double> v;
  for (std::size_t i = 0; i < size; ++i) v.push_back(n[i].as<double>());
  return v;
}

YAML::Node findNamed(YAML::Node list, const std::string& name) {
  if (list && list.IsSequence()) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (list[i]["name"] && list[i]["name"].as<std::string>() == name) return list[i];
    }
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

nlohmann::json toJson(const std::vector<double>& v) { return nlohmann::json(v); }

// Moves a person: the feet and heading of the person and of every keyframe of its timeline
// by the same amounts (the walk keeps its shape), and the keyframe times by a shift.
void varyHuman(YAML::Node person, const Variation& v, Draws& draws, nlohmann::json& drawn) {
  if (v.feet) {
    const std::vector<double> feet0 = numbers(person["feet"], 2, {0.0, 0.0});
    const Eigen::VectorXd x = draws.sample(*v.feet);
    const double dx = v.feet->offset ? x[0] : x[0] - feet0[0];
    const double dy = v.feet->offset ? x[1] : x[1] - feet0[1];
    const std::vector<double> feet = {feet0[0] + dx, feet0[1] + dy};
    person["feet"] = feet;
    drawn["feet"] = toJson(feet);
    if (person["timeline"]) {
      for (std::size_t i = 0; i < person["timeline"].size(); ++i) {
        YAML::Node k = person["timeline"][i];
        if (!k["feet"]) continue;  // a keyframe without feet keeps the person's, moved above
        const std::vector<double> f = numbers(k["feet"], 2, {});
        k["feet"] = std::vector<double>{f[0] + dx, f[1] + dy};
      }
    }
  }
  if (v.heading) {
    const double h0 = person["heading"] ? person["heading"].as<double>() : 0.0;
    const double x = draws.sample(*v.heading)[0];
    const double d = v.heading->offset ? x : x - h0;
    person["heading"] = h0 + d;
    drawn["heading"] = h0 + d;
    if (person["timeline"]) {
      for (std::size_t i = 0; i < person["timeline"].size(); ++i) {
        YAML::Node k = person["timeline"][i];
        if (k["heading"]) k["heading"] = k["heading"].as<double>() + d;
      }
    }
  }
  if (v.time) {
    const double d = draws.sample(*v.time)[0];
    drawn["time_shift"] = d;
    for (std::size_t i = 0; i < person["timeline"].size(); ++i) {
      YAML::Node k = person["timeline"][i];
      k["time"] = k["time"].as<double>() + d;
    }
  }
}

void moveBy(YAML::Node obstacle, const std::vector<double>& delta) {
  const std::vector<double> p0 = numbers(obstacle["position"], 3, {0.0, 0.0, 0.0});
  obstacle["position"] = std::vector<double>{p0[0] + delta[0], p0[1] + delta[1], p0[2] + delta[2]};
}

void varyObstacle(YAML::Node root, const Variation& v, Draws& draws, nlohmann::json& drawn) {
  YAML::Node obstacle = findNamed(root["obstacles"], v.name);
  const std::vector<double> p0 = numbers(obstacle["position"], 3, {0.0, 0.0, 0.0});
  const Eigen::VectorXd x = draws.sample(*v.position);
  std::vector<double> delta(3);
  for (int i = 0; i < 3; ++i) delta[static_cast<std::size_t>(i)] = v.position->offset ? x[i] : x[i] - p0[static_cast<std::size_t>(i)];
  moveBy(obstacle, delta);
  drawn["position"] = toJson(numbers(obstacle["position"], 3, {}));
  // A balloon and its rod are one body in the simulation: the partner moves with it.
  const YAML::Node balloons = root["simulation"] ? root["simulation"]["balloons"] : YAML::Node();
  if (balloons && balloons.IsSequence()) {
    for (std::size_t i = 0; i < balloons.size(); ++i) {
      const std::string b = balloons[i]["balloon"].as<std::string>(), r = balloons[i]["rod"].as<std::string>();
      if (b == v.name) moveBy(findNamed(root["obstacles"], r), delta);
      if (r == v.name) moveBy(findNamed(root["obstacles"], b), delta);
    }
  }
}

}  // namespace

VariedScenario varyScenario(const BatchSpec& batch, const RunKey& key) {
  YAML::Node root = YAML::Load(batch.scenario_texts.at(key.scenario));
  VariedScenario out;
  out.drawn = nlohmann::json::array();
  Draws draws(key.seed);
  for (const Variation& v : batch.vary) {
    nlohmann::json d;
    if (v.target == Variation::Target::Human) {
      d["human"] = v.name;
      varyHuman(findNamed(root["humans"], v.name), v, draws, d);
    } else {
      d["obstacle"] = v.name;
      varyObstacle(root, v, draws, d);
    }
    out.drawn.push_back(d);
  }

  // The file is kept apart from its folder: the robot's URDF by its absolute path.
  namespace fs = std::filesystem;
  const fs::path urdf(root["robot"]["urdf"].as<std::string>());
  if (!urdf.is_absolute()) {
    const fs::path base = fs::absolute(fs::path(batch.scenarios.at(key.scenario)).parent_path());
    root["robot"]["urdf"] = (base / urdf).lexically_normal().string();
  }
  // What the run plans with, so that `safeplan plan` on this file alone repeats it (with
  // the configuration's options).
  const Configuration& c = batch.configurations.at(key.configuration);
  root["planner"]["seed"] = key.seed;
  root["planner"]["threads"] = c.threads.value_or(batch.threads);
  root["planner"]["time"] = batch.planningTime();

  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << root;
  out.yaml = std::string(e.c_str()) + "\n";
  return out;
}

}  // namespace safeplan::batch
