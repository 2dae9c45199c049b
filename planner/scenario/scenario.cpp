#include "safeplan/scenario/scenario.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "safeplan/model/configuration.hpp"
#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/safety/awareness.hpp"
#include "safeplan/safety/clearance.hpp"
#include "safeplan/humans/awareness.hpp"
#include "safeplan/humans/human_parameters.hpp"
#include "scene_parsing.hpp"
#include "safeplan/base/yaml_reader.hpp"
#include "safeplan/base/error.hpp"

namespace safeplan {
namespace {

// Joint values by name: `required` names the joints that must all be present (the group).
Eigen::VectorXd readJointMap(const yaml::Field& f, const RobotModel& model, const JointGroup& group,
                             const Eigen::VectorXd& base_values, bool group_complete) {
  if (!f.node.IsMap()) f.fail("expected a map of joint names to values");
  Eigen::VectorXd values = base_values;
  for (const std::string& name : f.keys()) {
    const yaml::Field v = f.at(name);
    const int j = model.jointIndex(name);
    if (j < 0) v.fail("unknown joint '" + name + "' in " + model.source());
    const double x = v.asDouble();
    const JointLimits& lim = model.joints()[static_cast<std::size_t>(j)].limits;
    if (x < lim.lower || x > lim.upper) {
      v.fail("value " + numberText(x) + " is outside the joint limits [" + numberText(lim.lower) + ", " +
             numberText(lim.upper) + "]");
    }
    values[j] = x;
  }
  if (group_complete) {
    for (const std::string& name : group.jointNames()) {
      if (!f.node[name]) f.fail("missing the group joint '" + name + "'");
    }
  }
  return values;
}

humans::ArmPosture readArm(const yaml::Field& f) {
  f.requireMap({"shoulder_flexion", "shoulder_abduction", "elbow_flexion"});
  humans::ArmPosture arm;
  if (f.has("shoulder_flexion")) arm.shoulder_flexion = f.at("shoulder_flexion").asDouble();
  if (f.has("shoulder_abduction")) arm.shoulder_abduction = f.at("shoulder_abduction").asDouble();
  if (f.has("elbow_flexion")) arm.elbow_flexion = f.at("elbow_flexion").asDouble();
  return arm;
}

// The posture keys shared by a person and a keyframe.
void readPosture(const yaml::Field& f, humans::HumanPosture& p) {
  if (f.has("feet")) {
    const auto xy = f.at("feet").asDoubles(2);
    p.feet = Eigen::Vector2d(xy[0], xy[1]);
  }
  if (f.has("heading")) p.heading = f.at("heading").asDouble();
  if (f.has("left_arm")) p.left_arm = readArm(f.at("left_arm"));
  if (f.has("right_arm")) p.right_arm = readArm(f.at("right_arm"));
  if (f.has("head")) {
    const yaml::Field h = f.at("head");
    h.requireMap({"yaw", "pitch"});
    if (h.has("yaw")) p.head_yaw = h.at("yaw").asDouble();
    if (h.has("pitch")) p.head_pitch = h.at("pitch").asDouble();
  }
}

ScenarioHuman readHuman(const yaml::Field& item, double floor_z, double snapshot_time, const std::string& frame) {
  if (item.has("parts")) {
    item.requireMap({"name", "parts", "head_pose"});
    const std::string name = item.at("name").asString();
    const yaml::Field head = item.at("head_pose");
    head.requireMap({"position", "rpy", "quaternion"});
    try {
      return {humans::HumanModel(name, readObstacles(item.at("parts")), readPose(head), frame), std::nullopt};
    } catch (const std::invalid_argument& e) {
      item.fail(e.what());
    }
  }
  item.requireMap({"name", "height", "feet", "heading", "left_arm", "right_arm", "head", "timeline"});
  humans::HumanParameters p;
  p.name = item.at("name").asString();
  p.frame = frame;
  p.floor_z = floor_z;
  if (item.has("height")) p.height = item.at("height").asDouble();
  readPosture(item, p.posture);
  try {
    if (!item.has("timeline")) return {humans::buildHuman(p), std::nullopt};
    const yaml::Field list = item.at("timeline");
    list.requireSequence();
    std::vector<humans::Keyframe> keyframes;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const yaml::Field k = list.at(i);
      k.requireMap({"time", "feet", "heading", "left_arm", "right_arm", "head"});
      humans::Keyframe frame_k;
      frame_k.time = k.at("time").asDouble();
      frame_k.posture = p.posture;  // unspecified keys keep the person's own posture
      readPosture(k, frame_k.posture);
      keyframes.push_back(frame_k);
    }
    humans::Timeline timeline(p, std::move(keyframes));
    return {humans::buildHuman(timeline.at(snapshot_time)), std::move(timeline)};
  } catch (const std::invalid_argument& e) {
    item.fail(e.what());
  }
}

// What a configuration touches, in words, or "" when it is free, decided exactly. Each pair
// whose bounding-sphere distance (a lower bound of the exact one) is positive is apart; only
// the others get an exact distance, and the pair named is the deepest contact, the first of
// equal ones, as DistanceEngine::evaluate() would name it. (Checking the start and the goal
// with evaluate(Exact), every pair through FCL, took 1.3 ms of the 30 in which a plan process
// is to start planning: issue 11.)
std::string contactAt(const DistanceEngine& engine, const Eigen::VectorXd& q) {
  const auto ws = engine.makeWorkspace();
  std::vector<double> bounds;
  engine.obstacleDistanceBounds(q.data(), *ws, bounds);
  const std::size_t n_obs = engine.obstacles().size();
  double deepest = std::numeric_limits<double>::infinity();
  std::size_t at = bounds.size();
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    if (bounds[i] > 0.0) continue;
    const double d = engine.pairDistance(q.data(), i / n_obs, i % n_obs, DistanceModel::Exact, *ws);
    if (d <= 0.0 && d < deepest) deepest = d, at = i;
  }
  if (at < bounds.size()) {
    return "link '" + engine.linkName(LinkSlot{static_cast<int>(at / n_obs)}) + "' is in collision with '" +
           engine.obstacles()[at % n_obs].name + "'";
  }
  std::pair<int, int> pair{-1, -1};
  if (engine.selfCollision(q.data(), *ws, &pair)) {
    const auto& links = engine.model().links();
    return "self-collision between '" + links[static_cast<std::size_t>(pair.first)].name + "' and '" +
           links[static_cast<std::size_t>(pair.second)].name + "'";
  }
  return "";
}

// simulation.balloons: each names a sphere obstacle and the cylinder that holds it (from
// below or, hung, from above).
std::vector<BalloonSpec> readBalloons(const yaml::Field& list, const std::vector<Obstacle>& obstacles) {
  list.requireSequence();
  std::vector<BalloonSpec> out;
  std::vector<std::size_t> used;
  const auto find = [&](const yaml::Field& f, ShapeType type) {
    const std::string name = f.asString();
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      if (obstacles[i].name != name) continue;
      if (obstacles[i].shape.type != type) f.fail("obstacle '" + name + "' is not a " + shapeTypeName(type));
      for (const std::size_t u : used) {
        if (u == i) f.fail("obstacle '" + name + "' is already part of a balloon");
      }
      used.push_back(i);
      return i;
    }
    f.fail("no obstacle named '" + name + "'");
  };
  for (std::size_t i = 0; i < list.size(); ++i) {
    const yaml::Field item = list.at(i);
    item.requireMap({"balloon", "rod", "mass", "stiffness", "damping"});
    BalloonSpec b;
    b.balloon = find(item.at("balloon"), ShapeType::Sphere);
    b.rod = find(item.at("rod"), ShapeType::Cylinder);
    const auto positive = [&](const char* key, const char* unit) {
      const yaml::Field v = item.at(key);
      const double x = v.asDouble();
      if (!(x > 0.0)) v.fail("expected a positive value in " + std::string(unit) + ", found " + numberText(x));
      return x;
    };
    if (item.has("mass")) b.mass = positive("mass", "kg");
    if (item.has("stiffness")) b.stiffness = positive("stiffness", "N m/rad");
    if (item.has("damping")) b.damping = positive("damping", "N m s/rad");
    // The rod holds the balloon: its end nearer the balloon reaches the surface (1 cm slack).
    const Obstacle& ball = obstacles[b.balloon];
    const RodEnds ends = rodEnds(obstacles[b.rod], ball);
    if ((ends.root_p_holder - ball.root_T_obstacle.translation()).norm() - ball.shape.radius > 0.01) {
      item.at("rod").fail("neither end of the rod reaches the balloon (more than 1 cm from its surface)");
    }
    out.push_back(b);
  }
  return out;
}

}  // namespace

RodEnds rodEnds(const Obstacle& rod, const Obstacle& balloon) {
  const Eigen::Vector3d half = rod.root_T_obstacle.linear().col(2) * (0.5 * rod.shape.length);
  const Eigen::Vector3d c = rod.root_T_obstacle.translation();
  const Eigen::Vector3d centre = balloon.root_T_obstacle.translation();
  const Eigen::Vector3d a = c + half, b = c - half;
  if ((a - centre).norm() <= (b - centre).norm()) return {a, b};
  return {b, a};
}

std::vector<Obstacle> Scenario::allObstacles() const {
  std::vector<Obstacle> all = scene.obstacles;
  for (const ScenarioHuman& h : humans) all.insert(all.end(), h.model.parts().begin(), h.model.parts().end());
  return all;
}

std::vector<Viewer> Scenario::viewers() const {
  std::vector<Viewer> out;
  out.reserve(humans.size());
  for (const ScenarioHuman& h : humans) out.push_back(humans::viewerOf(h.model));
  return out;
}

void rebuildEngine(Scenario& scenario) {
  DistanceEngineOptions options;
  options.reference = scenario.reference;
  options.sphere_tolerance = scenario.planner.sphere_tolerance;
  options.exact_below = scenario.planner.exact_below;
  scenario.engine = std::make_shared<DistanceEngine>(*scenario.scene.robot, *scenario.scene.group, scenario.allObstacles(),
                                                     scenario.scene.self_collision_exemptions, options);
}

namespace {
bool allowedSphereTolerance(double t) { return t >= kMinSphereTolerance && t <= kMaxSphereTolerance; }

std::string sphereToleranceExpected() {
  std::ostringstream out;
  out << "expected a covering tolerance from " << kMinSphereTolerance << " to " << kMaxSphereTolerance << " m";
  return out.str();
}

bool allowedExactBelow(double d) { return d >= 0.0 && d <= kMaxExactBelow; }

std::string exactBelowExpected() {
  std::ostringstream out;
  out << "expected a distance from 0 (spheres only) to " << kMaxExactBelow << " m below which pairs are measured exactly";
  return out.str();
}
}  // namespace

void setSphereTolerance(Scenario& scenario, double tolerance) {
  if (!allowedSphereTolerance(tolerance)) {
    throw SettingError("sphere_tolerance", sphereToleranceExpected());
  }
  scenario.planner.sphere_tolerance = tolerance;
  rebuildEngine(scenario);
}

void setExactBelow(Scenario& scenario, double distance) {
  if (!allowedExactBelow(distance)) throw SettingError("exact_below", exactBelowExpected());
  scenario.planner.exact_below = distance;
  rebuildEngine(scenario);
}

const std::shared_ptr<DistanceEngine>& checkedEngine(const Scenario& scenario) {
  const auto fail = [](const std::string& what) {
    throw std::logic_error("Scenario::engine " + what + ": call rebuildEngine() after editing a scenario's obstacles or people");
  };
  if (!scenario.engine) fail("is not built");
  if (scenario.engine->sphereTolerance() != scenario.planner.sphere_tolerance) fail("has another sphere tolerance");
  if (scenario.engine->options().exact_below != scenario.planner.exact_below) fail("has another exact_below");
  const std::vector<Obstacle> expected = scenario.allObstacles();
  const std::vector<Obstacle>& built = scenario.engine->obstacles();
  if (built.size() != expected.size()) fail("has another number of obstacles");
  for (std::size_t i = 0; i < built.size(); ++i) {
    const Obstacle& a = built[i];
    const Obstacle& b = expected[i];
    if (a.name != b.name || a.shape.type != b.shape.type || a.shape.size != b.shape.size || a.shape.radius != b.shape.radius ||
        a.shape.length != b.shape.length || a.root_T_obstacle.matrix() != b.root_T_obstacle.matrix() || a.weight != b.weight) {
      fail("does not match obstacle '" + b.name + "'");
    }
  }
  return scenario.engine;
}

namespace {

Scenario readScenario(const yaml::Field& root, const std::string& path) {
  root.requireMap({"robot", "start", "goal", "obstacles", "floor_z", "humans", "awareness", "planner", "simulation"});
  Scenario sc;
  sc.scene.source = path;
  readRobot(root.at("robot"), sc.scene);
  const RobotModel& model = *sc.scene.robot;
  const JointGroup& group = *sc.scene.group;
  if (root.has("obstacles")) sc.scene.obstacles = readObstacles(root.at("obstacles"));
  if (root.has("floor_z")) sc.floor_z = root.at("floor_z").asDouble();

  if (root.has("planner")) {
    const yaml::Field f = root.at("planner");
    f.requireMap({"alpha", "epsilon", "sphere_tolerance", "exact_below", "time", "threads", "seed", "snapshot_time", "range"});
    if (f.has("alpha")) {
      const auto a = f.at("alpha").asDoubles(2);
      if (a[0] < 0 || a[1] < 0 || std::abs(a[0] + a[1] - 1.0) > 1e-9) {
        f.at("alpha").fail("expected two non-negative weights that add up to 1");
      }
      sc.planner.alpha_clearance = a[0];
      sc.planner.alpha_awareness = a[1];
    }
    if (f.has("epsilon")) {
      sc.planner.epsilon = f.at("epsilon").asDouble();
      // SegmentClearance's floor, said here where the file can be named.
      if (!(sc.planner.epsilon >= kSmallestEpsilon)) f.at("epsilon").fail("expected a clearance accuracy [m] of at least 0.0001");
    }
    if (f.has("sphere_tolerance")) {
      const double t = f.at("sphere_tolerance").asDouble();
      if (!allowedSphereTolerance(t)) f.at("sphere_tolerance").fail(sphereToleranceExpected());
      sc.planner.sphere_tolerance = t;
    }
    if (f.has("exact_below")) {
      const double d = f.at("exact_below").asDouble();
      if (!allowedExactBelow(d)) f.at("exact_below").fail(exactBelowExpected());
      sc.planner.exact_below = d;
    }
    if (f.has("time")) {
      sc.planner.time = f.at("time").asDouble();
      if (!allowedPlanningTime(sc.planner.time)) f.at("time").fail(planningTimeExpected());
    }
    if (f.has("threads")) {
      const long long t = f.at("threads").asInteger();
      if (t < 0 || t > 256) f.at("threads").fail("expected 0 (one per core) to 256 threads");
      sc.planner.threads = static_cast<int>(t);
    }
    if (f.has("seed")) {
      const long long s = f.at("seed").asInteger();
      if (s < 0) f.at("seed").fail("expected a non-negative seed");
      sc.planner.seed = static_cast<std::uint64_t>(s);
    }
    if (f.has("snapshot_time")) sc.planner.snapshot_time = f.at("snapshot_time").asDouble();
    if (f.has("range")) {
      const double r = f.at("range").asDouble();
      if (!allowedSteeringStep(r)) f.at("range").fail(steeringStepExpected());
      sc.planner.range = r;
    }
  }
  if (root.has("awareness")) {
    const yaml::Field f = root.at("awareness");
    f.requireMap({"threshold", "resolution"});
    if (f.has("threshold")) sc.awareness.threshold = readPositive(f.at("threshold"));
    if (f.has("resolution")) {
      sc.awareness.resolution = f.at("resolution").asDouble();
      // SegmentAwareness's floor, said here where the file can be named.
      if (!(sc.awareness.resolution >= kSmallestAwarenessResolution)) f.at("resolution").fail("expected a distance [m] of at least 0.001");
    }
  }
  if (root.has("simulation")) {
    const yaml::Field f = root.at("simulation");
    f.requireMap({"duration", "camera", "balloons"});
    if (f.has("duration")) {
      sc.simulation.duration = f.at("duration").asDouble();
      if (sc.simulation.duration < 0) f.at("duration").fail("expected a duration >= 0 s");
    }
    if (f.has("camera")) {
      const yaml::Field c = f.at("camera");
      c.requireMap({"position", "target", "fov"});
      if (c.has("position")) sc.simulation.camera.position = c.at("position").asVector3();
      if (c.has("target")) sc.simulation.camera.target = c.at("target").asVector3();
      if (c.has("fov")) {
        sc.simulation.camera.fov = readPositive(c.at("fov"));
        if (sc.simulation.camera.fov >= 3.14159265358979) c.at("fov").fail("expected a field of view below pi rad");
      }
      if ((sc.simulation.camera.position - sc.simulation.camera.target).norm() < 1e-6) {
        c.fail("the camera position and target coincide");
      }
    }
    if (f.has("balloons")) sc.simulation.balloons = readBalloons(f.at("balloons"), sc.scene.obstacles);
  }

  if (root.has("humans")) {
    const yaml::Field list = root.at("humans");
    list.requireSequence();
    std::vector<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      ScenarioHuman h = readHuman(list.at(i), sc.floor_z, sc.planner.snapshot_time, model.rootLink());
      for (const auto& n : names) {
        if (n == h.model.name()) list.at(i).at("name").fail("duplicate human name '" + n + "'");
      }
      names.push_back(h.model.name());
      sc.humans.push_back(std::move(h));
    }
  }

  // Start: every group joint; the other joints (e.g. the other arm) stay where it says.
  const yaml::Field start = root.at("start");
  sc.reference = readJointMap(start, model, group, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints().size())), true);
  sc.start = groupConfiguration(group, sc.reference);
  sc.start_location = start.location();

  rebuildEngine(sc);
  const DistanceEngine& engine = *sc.engine;
  if (const std::string c = contactAt(engine, sc.start); !c.empty()) start.fail("the start configuration is not free: " + c);

  const yaml::Field goal = root.at("goal");
  goal.requireMap({"joints", "pose"});
  if (goal.has("joints") == goal.has("pose")) goal.fail("give exactly one of 'joints' or 'pose'");
  if (goal.has("joints")) {
    const yaml::Field j = goal.at("joints");
    sc.goal.kind = GoalSpec::Kind::Joints;
    sc.goal_location = j.location();
    const Eigen::VectorXd all = readJointMap(j, model, group, sc.reference, true);
    for (Eigen::Index k = 0; k < all.size(); ++k) {
      if (all[k] != sc.reference[k] && group.indexOf(model.joints()[static_cast<std::size_t>(k)].name) < 0) {
        j.fail("joint '" + model.joints()[static_cast<std::size_t>(k)].name + "' is not in the group; only the start sets it");
      }
    }
    sc.goal.joints = groupConfiguration(group, all);
    if (const std::string c = contactAt(engine, sc.goal.joints); !c.empty()) j.fail("the goal configuration is not free: " + c);
  } else {
    const yaml::Field p = goal.at("pose");
    p.requireMap({"link", "position", "rpy", "quaternion", "position_tolerance", "orientation_tolerance"});
    sc.goal.kind = GoalSpec::Kind::Pose;
    const std::string link = p.has("link") ? p.at("link").asString() : group.tipLinks().front();
    sc.goal.pose.tip_link = model.linkIndex(link);
    if (sc.goal.pose.tip_link < 0 || !group.moves(sc.goal.pose.tip_link)) {
      (p.has("link") ? p.at("link") : p).fail("link '" + link + "' is not moved by the group");
    }
    sc.goal.pose.root_T_tip = readPose(p);
    if (p.has("position_tolerance")) sc.goal.pose.position_tolerance = readPositive(p.at("position_tolerance"));
    if (p.has("orientation_tolerance")) sc.goal.pose.orientation_tolerance = readPositive(p.at("orientation_tolerance"));
    sc.goal_location = p.location();
    // The configurations that reach the pose are found once, by plan() (planning layer),
    // which also reports a pose that no valid configuration reaches.
  }
  return sc;
}

}  // namespace

std::string planningTimeExpected() {
  return "expected a planning time above 0 s and at most " + numberText(kLongestPlanningTime) + " s";
}

std::string steeringStepExpected() { return "expected a finite joint-space distance [rad] of at least 0.001"; }

Scenario loadScenario(const std::string& path) { return readScenario(yaml::loadFile(path), path); }

Scenario parseScenario(const std::string& text, const std::string& source) {
  return readScenario(yaml::loadText(text, source), source);
}

World loadWorld(const std::string& path) {
  const yaml::Field root = yaml::loadFile(path);
  World w;
  if (root.has("start")) {
    w.scenario = loadScenario(path);
    w.scene = w.scenario->scene;
    w.obstacles = w.scenario->allObstacles();
    w.engine = w.scenario->engine;
    w.viewers = w.scenario->viewers();
    w.awareness = w.scenario->awareness;
  } else {
    w.scene = loadScene(path);
    w.obstacles = w.scene.obstacles;
    w.engine = std::make_shared<DistanceEngine>(*w.scene.robot, *w.scene.group, w.obstacles, w.scene.self_collision_exemptions);
  }
  return w;
}

}  // namespace safeplan
