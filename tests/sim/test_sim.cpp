// The physics harness end to end (issue 5): contacts with a balloon, distances that agree
// with the distance engine, a person walking into the arm's way seen on time, SIM.json built
// and written whole by the library, the frames' part included.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "safeplan/base/error.hpp"
#include "safeplan/collision/distance_engine.hpp"
#include "safeplan/model/inverse_kinematics.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/frame_recorder.hpp"
#include "safeplan/sim/sim_report.hpp"
#include "safeplan/sim/simulation.hpp"
#include "test_support.hpp"

namespace safeplan::sim {
namespace {

// Which arm a Baxter link belongs to: right_* and the right gripper's fingers r_gripper_*.
bool onRightArm(const std::string& link) { return link.rfind("right_", 0) == 0 || link.rfind("r_gripper_", 0) == 0; }
bool onLeftArm(const std::string& link) { return link.rfind("left_", 0) == 0 || link.rfind("l_gripper_", 0) == 0; }

namespace fs = std::filesystem;

const Scenario& balloons() {
  static const Scenario s = loadScenario(test::sourcePath("scenarios/balloons.yaml"));
  return s;
}

PlanPath planOf(std::vector<Eigen::VectorXd> path) {
  PlanPath p;
  p.source = "test plan";
  p.path = std::move(path);
  return p;
}

std::size_t obstacleIndex(const Scenario& sc, const std::string& name) {
  const auto all = sc.allObstacles();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].name == name) return i;
  }
  ADD_FAILURE() << "no obstacle " << name;
  return 0;
}

// A configuration with the gripper at a balloon's centre, found by IK from the start.
Eigen::VectorXd intoTheBalloon(const Scenario& sc, const std::string& balloon) {
  GroupKinematics fk(*sc.scene.robot, *sc.scene.group, sc.reference);
  PoseGoal goal;
  goal.tip_link = sc.scene.robot->linkIndex("right_gripper");
  goal.root_T_tip.translation() = sc.allObstacles()[obstacleIndex(sc, balloon)].root_T_obstacle.translation();
  goal.position_tolerance = 0.01;
  goal.orientation_tolerance = 4.0;  // any orientation
  const auto q = solveIk(goal, fk, sc.start.data());
  EXPECT_TRUE(q.has_value());
  return q.value_or(sc.start);
}

TEST(Sim, DrivingThroughABalloonRecordsAContactAndMovesIt) {
  const Scenario& sc = balloons();
  SimulationOptions options;
  options.duration = 8.0;  // the plan, then time for the balloon to swing back
  Simulation sim(sc, planOf({sc.start, intoTheBalloon(sc, "balloon_near"), sc.start}), options);
  sim.run();
  const SimulationSummary s = sim.summary();
  bool touched_balloon = false;
  for (const ContactSummary& c : s.contacts) touched_balloon |= c.other == "balloon_near" && c.total_impulse > 0.0;
  EXPECT_TRUE(touched_balloon);
  ASSERT_EQ(s.balloons.size(), sc.simulation.balloons.size());
  EXPECT_EQ(s.balloons[0].name, "balloon_near");
  EXPECT_GT(s.balloons[0].max_displacement, 0.05);  // pushed well aside, not just grazed
  EXPECT_LT(s.balloons[0].final_displacement, 0.01);  // and the rod's spring brought it back
  for (std::size_t b = 1; b < s.balloons.size(); ++b) {
    EXPECT_LT(s.balloons[b].max_displacement, 1e-4) << s.balloons[b].name << " was not touched";
  }
  EXPECT_LT(s.min_clearance[0].distance, 0.0);      // the measurement saw the overlap too
  // The contact is in the per-step series, at the times the arm was in the balloon.
  std::size_t steps_with_contact = 0;
  for (const StepRecord& r : sim.steps()) steps_with_contact += !r.contacts.empty();
  EXPECT_GT(steps_with_contact, 0u);
}

// A balloon hung from the ceiling swings about its string's upper end: pushed by the gripper,
// the balloon (and the string's lower end) move, the upper end stays on the ceiling, and the
// spring brings the balloon back.
TEST(Sim, AHungBalloonSwingsAboutTheStringsUpperEnd) {
  const Scenario& sc = balloons();
  std::size_t spec = sc.simulation.balloons.size();
  for (std::size_t b = 0; b < sc.simulation.balloons.size(); ++b) {
    if (sc.scene.obstacles[sc.simulation.balloons[b].balloon].name == "balloon_above") spec = b;
  }
  ASSERT_LT(spec, sc.simulation.balloons.size());
  const std::size_t string = sc.simulation.balloons[spec].rod, ball = sc.simulation.balloons[spec].balloon;
  const RodEnds rest = rodEnds(sc.scene.obstacles[string], sc.scene.obstacles[ball]);
  ASSERT_GT(rest.root_p_anchor.z(), rest.root_p_holder.z());  // hung: the anchor is above
  SimulationOptions options;
  options.duration = 8.0;
  Simulation sim(sc, planOf({sc.start, intoTheBalloon(sc, "balloon_above"), sc.start}), options);
  double anchor_moved = 0.0, holder_moved = 0.0;
  while (!sim.finished()) {
    sim.advance();
    const auto& now = sim.world().obstacles();
    const RodEnds e = rodEnds(now[string], now[ball]);
    anchor_moved = std::max(anchor_moved, (e.root_p_anchor - rest.root_p_anchor).norm());
    holder_moved = std::max(holder_moved, (e.root_p_holder - rest.root_p_holder).norm());
  }
  const SimulationSummary s = sim.summary();
  EXPECT_GT(s.balloons[spec].max_displacement, 0.05);
  EXPECT_LT(s.balloons[spec].final_displacement, 0.01);
  EXPECT_GT(holder_moved, 0.05);
  EXPECT_LT(anchor_moved, 2e-3);  // the hinge holds the string on the ceiling
}

// Both arms (scenarios/both_arms.yaml, 14 joints): the simulation drives every joint of the
// group along the plan and measures both arms. Each gripper is driven into its own balloon
// at once (the right one into balloon_near, the left one into balloon_left) and back: to
// half the balloon's radius deep on the side it comes from. (Driven to the centre, the
// complete gripper pushed balloon_near 0.17 m aside, into balloon_far 0.16 m beyond it,
// which then swung with no contact of the robot's; half as deep it pushes it 0.12 m.)
TEST(Sim, BothArmsAreDrivenAndEachArmsContactIsRecorded) {
  const Scenario sc = loadScenario(test::sourcePath("scenarios/both_arms.yaml"));
  const JointGroup& group = *sc.scene.group;
  ASSERT_EQ(group.dof(), 14u);
  Eigen::VectorXd into = sc.start;
  for (const char* side : {"right", "left"}) {
    const JointGroup arm(*sc.scene.robot, "base", {std::string(side) + "_gripper"});
    GroupKinematics fk(*sc.scene.robot, arm, sc.reference);
    PoseGoal goal;
    goal.tip_link = sc.scene.robot->linkIndex(std::string(side) + "_gripper");
    const std::string balloon = std::string(side) == "right" ? "balloon_near" : "balloon_left";
    Eigen::VectorXd seed(7);
    for (std::size_t j = 0; j < 7; ++j) seed[static_cast<Eigen::Index>(j)] = sc.start[group.indexOf(arm.jointNames()[j])];
    const Obstacle ball = sc.allObstacles()[obstacleIndex(sc, balloon)];
    const Eigen::Vector3d centre = ball.root_T_obstacle.translation();
    fk.setConfiguration(seed);
    const Eigen::Vector3d from = fk.rootTLink(goal.tip_link).translation();
    goal.root_T_tip.translation() = centre + 0.5 * ball.shape.radius * (from - centre).normalized();
    goal.position_tolerance = 0.01;
    goal.orientation_tolerance = 4.0;  // any orientation
    const auto q = solveIk(goal, fk, seed.data());
    ASSERT_TRUE(q.has_value()) << side;
    for (std::size_t j = 0; j < 7; ++j) into[group.indexOf(arm.jointNames()[j])] = (*q)[static_cast<Eigen::Index>(j)];
  }
  SimulationOptions options;
  options.duration = 6.0;
  Simulation sim(sc, planOf({sc.start, into, sc.start}), options);
  sim.run();
  const SimulationSummary s = sim.summary();

  // Every joint of both arms followed the plan: at the via point each arm was where it was sent.
  const double via = sim.trajectory().duration() / 2.0;  // two segments of the same length
  const StepRecord* at_via = nullptr;
  for (const StepRecord& r : sim.steps()) {
    ASSERT_EQ(r.q.size(), 14);
    if (!at_via || std::abs(r.time - via) < std::abs(at_via->time - via)) at_via = &r;
  }
  ASSERT_NE(at_via, nullptr);
  EXPECT_LT((at_via->q_desired - into).lpNorm<Eigen::Infinity>(), 0.02);
  EXPECT_LT((at_via->q - into).head(7).lpNorm<Eigen::Infinity>(), 0.1) << "right arm";
  EXPECT_LT((at_via->q - into).tail(7).lpNorm<Eigen::Infinity>(), 0.1) << "left arm";
  EXPECT_LT(s.tracking_max, 0.1);

  // Both arms' contacts, each with its own balloon, and both balloons pushed.
  bool right = false, left = false;
  for (const ContactSummary& c : s.contacts) {
    right |= onRightArm(c.link) && c.other == "balloon_near" && c.total_impulse > 0.0;
    left |= onLeftArm(c.link) && c.other == "balloon_left" && c.total_impulse > 0.0;
  }
  EXPECT_TRUE(right) << "no contact of the right arm with balloon_near";
  EXPECT_TRUE(left) << "no contact of the left arm with balloon_left";
  ASSERT_EQ(s.balloons.size(), 3u);
  // A balloon an arm touched swung; one nothing touched stayed. (With the gripper the right
  // arm's way into balloon_near may brush balloon_far too: the contacts say which.)
  for (const BalloonSummary& b : s.balloons) {
    bool touched = false;
    for (const ContactSummary& c : s.contacts) touched |= c.other == b.name && c.total_impulse > 0.0;
    if (b.name != "balloon_far") {
      EXPECT_TRUE(touched) << b.name;
    }
    if (touched) {
      EXPECT_GT(b.max_displacement, 0.01) << b.name;
    } else {
      EXPECT_LT(b.max_displacement, 1e-4) << b.name;
    }
  }
  // The measurement saw both arms in their balloons.
  bool right_overlap = false, left_overlap = false;
  for (const StepRecord& r : sim.steps()) {
    const PairDistance& o = r.measurement.category_min[0];
    if (o.distance < 0.0 && o.link >= 0) {
      const std::string& link = sc.scene.robot->links()[static_cast<std::size_t>(o.link)].name;
      right_overlap |= onRightArm(link);
      left_overlap |= onLeftArm(link);
    }
  }
  EXPECT_TRUE(right_overlap);
  EXPECT_TRUE(left_overlap);
  // Awareness per tip, the worst of which is the reported one.
  ASSERT_EQ(s.max_awareness_per_tip.size(), 2u);
  EXPECT_DOUBLE_EQ(s.max_awareness, std::max(s.max_awareness_per_tip[0], s.max_awareness_per_tip[1]));
  EXPECT_GT(s.max_awareness_per_tip[1], 0.0);
  for (const StepRecord& r : sim.steps()) {
    ASSERT_EQ(r.measurement.tip_awareness.size(), 2u);
    const double worst_tip = std::max(r.measurement.tip_awareness[0], r.measurement.tip_awareness[1]);
    const double worst_person = *std::max_element(r.measurement.awareness.begin(), r.measurement.awareness.end());
    ASSERT_DOUBLE_EQ(worst_tip, worst_person) << "t = " << r.time;
  }
}

// Both arms: Bullet does not collide the robot with itself, so the measurement checks the
// self-collision pairs at the simulated configuration. The left gripper driven to where the
// (still) right hand is: a self-contact between the arms, recorded with its times, and none
// at the start.
TEST(Sim, BothArmsTouchingEachOtherIsASelfContact) {
  const Scenario sc = loadScenario(test::sourcePath("scenarios/both_arms.yaml"));
  const JointGroup& group = *sc.scene.group;
  const JointGroup left(*sc.scene.robot, "base", {"left_gripper"});
  GroupKinematics fk_both(*sc.scene.robot, group, sc.reference), fk(*sc.scene.robot, left, sc.reference);
  fk_both.setConfiguration(sc.start);
  PoseGoal goal;
  goal.tip_link = sc.scene.robot->linkIndex("left_gripper");
  goal.root_T_tip.translation() = fk_both.rootTLink(sc.scene.robot->linkIndex("right_hand")).translation();
  goal.position_tolerance = 0.01;
  goal.orientation_tolerance = 4.0;
  Eigen::VectorXd into = sc.start;
  const auto q = solveIk(goal, fk, sc.start.tail(7).eval().data());
  ASSERT_TRUE(q.has_value());
  for (std::size_t j = 0; j < 7; ++j) into[group.indexOf(left.jointNames()[j])] = (*q)[static_cast<Eigen::Index>(j)];
  SimulationOptions options;
  options.duration = 6.0;
  Simulation sim(sc, planOf({sc.start, into, sc.start}), options);
  sim.run();
  const SimulationSummary s = sim.summary();
  bool arms = false;
  for (const SelfContactSummary& c : s.self_contacts) {
    const bool l = onLeftArm(c.link) || onLeftArm(c.other);
    const bool r = onRightArm(c.link) || onRightArm(c.other);
    arms |= l && r && c.steps > 0 && c.first_time > 0.0;
  }
  EXPECT_TRUE(arms) << "no contact between the arms recorded (" << s.self_contacts.size() << " self-contacts)";
  EXPECT_TRUE(sim.steps().front().measurement.self_contacts.empty()) << "the start is free";
  const nlohmann::json summary = summaryJson(sim, s);
  EXPECT_EQ(summary["self_contact_count"], s.self_contacts.size());
}

TEST(Sim, APathThatKeepsClearRecordsNoContact) {
  const Scenario& sc = balloons();
  // Straighten the elbow: the gripper, in front of the torso 0.60 m left of balloon_near,
  // goes 0.15 m further forward and 0.21 m up, away from the balloons on its right; verified
  // clear by the engine. (Raising the shoulder from this start brings the elbow into the head.)
  Eigen::VectorXd away = sc.start;
  away[3] -= 0.5;  // right_e1: negative straightens the elbow
  DistanceEngineOptions options;
  options.reference = sc.reference;
  const DistanceEngine engine(*sc.scene.robot, *sc.scene.group, sc.allObstacles(), sc.scene.self_collision_exemptions,
                              options);
  const auto ws = engine.makeWorkspace();
  DistanceReport r;
  for (int k = 0; k <= 100; ++k) {
    const Eigen::VectorXd q = sc.start + (away - sc.start) * (k / 100.0);
    engine.evaluate(q.data(), DistanceModel::Exact, *ws, r);
    ASSERT_GT(r.min_distance, 0.03) << "the test path itself must be clear, at " << k;
    ASSERT_FALSE(r.self_collision);
  }
  Simulation sim(sc, planOf({sc.start, away, sc.start}));
  sim.run();
  const SimulationSummary s = sim.summary();
  EXPECT_TRUE(s.contacts.empty()) << s.contacts.front().link << " / " << s.contacts.front().other;
  EXPECT_TRUE(s.self_contacts.empty()) << s.self_contacts.front().link << " / " << s.self_contacts.front().other;
  for (const BalloonSummary& b : s.balloons) EXPECT_LT(b.max_displacement, 1e-4) << b.name;
  EXPECT_GT(s.min_clearance[0].distance, 0.0);
  EXPECT_FALSE(s.goal_reached);  // it came back to the start, which is not the goal
  EXPECT_LT(s.tracking_rms, 0.01);
}

TEST(Sim, MeasuredDistancesAgreeWithTheDistanceEngine) {
  const Scenario& sc = balloons();
  // Through the balloon, so the balloon moves and the obstacles' poses are the simulated ones.
  Simulation sim(sc, planOf({sc.start, intoTheBalloon(sc, "balloon_near"), sc.start}));
  int compared = 0;
  while (!sim.finished()) {
    for (int i = 0; i < 24 && !sim.finished(); ++i) sim.advance();  // every 0.1 s
    const PhysicsWorld& world = sim.world();
    // The engine built afresh from the obstacles where the simulation has them now, at the
    // simulated joint values, with its own (double precision) kinematics.
    DistanceEngineOptions options;
    options.reference = sc.reference;
    const DistanceEngine engine(*sc.scene.robot, *sc.scene.group, world.obstacles(), sc.scene.self_collision_exemptions,
                                options);
    const auto ws = engine.makeWorkspace();
    DistanceReport expected;
    const Eigen::VectorXd q = world.groupPositions();
    engine.obstacleDistances(q.data(), DistanceModel::Exact, *ws, expected);
    const std::vector<double> measured = sim.measurement().allPairDistances(world);
    ASSERT_EQ(measured.size(), expected.pair_distance.size());
    for (std::size_t i = 0; i < measured.size(); ++i) {
      ASSERT_NEAR(measured[i], expected.pair_distance[i], 1e-3) << "pair " << i << " at t=" << world.time();
    }
    // The step's category minima are the minima over all pairs (the pruning loses nothing).
    const StepMeasurement& m = sim.steps().back().measurement;
    for (std::size_t c = 0; c < 4; ++c) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t s = 0; s < engine.linkSlots().size(); ++s) {
        for (std::size_t o = 0; o < engine.obstacles().size(); ++o) {
          if (static_cast<std::size_t>(engine.obstacles()[o].category) == c) best = std::min(best, expected.distance(s, o));
        }
      }
      EXPECT_NEAR(m.category_min[c].distance, best, 1e-3) << "category " << c << " at t=" << world.time();
    }
    ++compared;
  }
  EXPECT_GT(compared, 10);
}

TEST(Sim, APersonWalkingIntoTheArmsWayIsSeenOnTime) {
  // Carl walks from 2.4 m in front of the robot to 1.0 m in 2 s, past the arm held still.
  const fs::path dir = fs::temp_directory_path() / ("safeplan-sim-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "walk.yaml").string();
  const std::string q = "{right_s0: 0.0, right_s1: -0.55, right_e0: 0.0, right_e1: 0.75, right_w0: 0.0, right_w1: 1.26, right_w2: 0.0}";
  std::ofstream(path) << "robot: {urdf: " << test::baxterUrdf() << ", base: base, tips: [right_gripper]}\n"
                      << "start: " << q << "\ngoal: {joints: " << q << "}\n"
                      << "humans:\n  - name: carl\n    height: 1.75\n    feet: [2.4, -0.8]\n    heading: 3.14159\n"
                      << "    timeline:\n      - {time: 0.0, feet: [2.4, -0.8]}\n      - {time: 2.0, feet: [1.0, -0.8]}\n";
  const Scenario sc = loadScenario(path);
  fs::remove_all(dir);
  const double threshold = 0.2;
  // When the distance engine says carl comes within the threshold of the arm at the start.
  const auto nearest = [&](double t) {
    const humans::HumanModel carl = humans::buildHuman(sc.humans[0].timeline->at(t));
    DistanceEngineOptions options;
    options.reference = sc.reference;
    const DistanceEngine engine(*sc.scene.robot, *sc.scene.group, carl.parts(), sc.scene.self_collision_exemptions, options);
    DistanceReport r;
    engine.obstacleDistances(sc.start.data(), DistanceModel::Exact, *engine.makeWorkspace(), r);
    return r.min_distance;
  };
  ASSERT_GT(nearest(0.0), threshold);
  ASSERT_LT(nearest(2.0), threshold);
  double lo = 0.0, hi = 2.0;
  for (int i = 0; i < 40; ++i) (nearest(0.5 * (lo + hi)) < threshold ? hi : lo) = 0.5 * (lo + hi);
  const double scripted = hi;

  SimulationOptions options;
  options.duration = 2.5;
  Simulation sim(sc, planOf({sc.start}), options);
  sim.run();
  double seen = -1.0;
  for (const StepRecord& r : sim.steps()) {
    const auto& m = r.measurement.category_min;
    if (std::min({m[1].distance, m[2].distance, m[3].distance}) < threshold) {
      seen = r.time;
      break;
    }
  }
  ASSERT_GE(seen, 0.0) << "never seen nearer than the threshold";
  EXPECT_NEAR(seen, scripted, 1.0 / options.control_rate) << "scripted " << scripted << " s, seen " << seen << " s";
  RecordProperty("scripted_s", std::to_string(scripted));
  RecordProperty("seen_s", std::to_string(seen));
  EXPECT_GT(sim.summary().time_near_humans, 0.0);
}

// The batch command calls the library in-process, so the library must write SIM.json whole,
// frames included, without the command line's help.
TEST(Sim, TheLibraryWritesTheWholeReportWithItsFrames) {
  const Scenario& sc = balloons();
  const fs::path dir = fs::temp_directory_path() / ("safeplan-sim-report-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  SimulationOptions options;
  options.duration = 0.3;
  Simulation sim(sc, planOf({sc.start}), options);
  FrameRecorder recorder((dir / "frames").string(), FrameOptions{10.0, 32, 24, false}, {});
  const FrameRecording frames = recorder.record(sim);
  EXPECT_FALSE(fs::exists(dir / "frames" / "frame_00003.png")) << "frames in place before commit()";
  recorder.commit();
  EXPECT_TRUE(sim.finished());
  EXPECT_EQ(frames.count, 4u);  // t = 0, 0.1, 0.2, 0.3 s
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_00003.png"));

  const nlohmann::json report = simReportJson(sim, "S.yaml", "P.json", frames);
  EXPECT_EQ(report["settings"]["scenario"], "S.yaml");
  EXPECT_EQ(report["settings"]["plan"], "P.json");
  const auto& f = report["settings"]["frames"];
  EXPECT_EQ(f["folder"], (dir / "frames").string());
  EXPECT_EQ(f["count"], 4);
  EXPECT_EQ(f["fps"], 10.0);
  EXPECT_EQ(f["size"], nlohmann::json({32, 24}));
  EXPECT_EQ(f["video"], frames.video ? nlohmann::json(*frames.video) : nlohmann::json(nullptr));
  EXPECT_EQ(report["series"]["t"].size(), sim.steps().size());
  EXPECT_EQ(report["summary"], summaryJson(sim, sim.summary()));
  EXPECT_FALSE(simReportJson(sim, "S.yaml", "P.json")["settings"].contains("frames"));

  const fs::path out = dir / "SIM.json";
  writeSimReport(out.string(), report);
  std::ifstream in(out);
  EXPECT_EQ(nlohmann::json::parse(in), report);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u) << "a temporary file left beside SIM.json";
  EXPECT_THROW(writeSimReport((dir / "no-such-folder" / "SIM.json").string(), report), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace safeplan::sim
