// safeplan simulate end to end: SIM.json written whole (series and summary) or not at all,
// and a bad plan file is one error naming the file and the field, exit status 2.
#include <gtest/gtest.h>

#include <ostream>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include "safeplan/model/inverse_kinematics.hpp"
#include "safeplan/model/kinematics.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

struct RunResult {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class SimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("safeplan-sim-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult run(const std::string& args) {
    const std::string cmd = std::string(SAFEPLAN_CLI) + " " + args + " >" + (dir_ / "stdout").string() + " 2>" +
                            (dir_ / "stderr").string();
    const int raw = std::system(cmd.c_str());
    RunResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(dir_ / "stdout");
    r.err = slurp(dir_ / "stderr");
    return r;
  }
  std::string writePlan(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  // Files in the folder other than the ones the test made (a temporary file left behind).
  std::vector<std::string> strayFiles(const std::vector<std::string>& known) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (std::find(known.begin(), known.end(), n) == known.end()) out.push_back(n);
    }
    return out;
  }
  fs::path dir_;
};

const std::string kNames = R"(["right_s0","right_s1","right_e0","right_e1","right_w0","right_w1","right_w2"])";
// scenarios/balloons.yaml's start and goal, read from the file (simulate refuses a path whose
// first row is not the scenario's start).
const safeplan::Scenario& balloons() {
  static const safeplan::Scenario s = safeplan::loadScenario(safeplan::test::sourcePath("scenarios/balloons.yaml"));
  return s;
}
const std::string kStart = safeplan::test::jsonRow(balloons().start);
const std::string kGoal = safeplan::test::jsonRow(balloons().goal.joints);
// The start with right_e1 (index 3) past its upper limit, 2.618 rad.
const std::string kStartOutOfLimits = [] {
  Eigen::VectorXd q = balloons().start;
  q[3] = 2.9;
  return safeplan::test::jsonRow(q);
}();

TEST_F(SimCli, WritesTheSeriesAndTheSummary) {
  const std::string plan = writePlan("plan.json", R"({"joint_names": )" + kNames + R"(, "path": [)" + kStart + "," + kGoal + "]}");
  const std::string out = (dir_ / "SIM.json").string();
  const RunResult r = run("simulate " + safeplan::test::sourcePath("scenarios/balloons.yaml") + " --plan " + plan +
                          " --out " + out + " --duration 1.0");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["settings"]["physics_rate"], 1000.0);
  EXPECT_EQ(j["settings"]["control_rate"], 240.0);
  EXPECT_EQ(j["settings"]["distance_model"], "exact");
  const auto& series = j["series"];
  const std::size_t n = series["t"].size();
  EXPECT_EQ(n, 241u);  // t = 0 and 240 control steps in one second
  EXPECT_NEAR(series["t"].back().get<double>(), 1.0, 1e-9);
  EXPECT_EQ(series["q"].size(), n);
  EXPECT_EQ(series["q"][0].size(), 7u);
  for (const char* c : {"object", "limb", "torso", "head"}) EXPECT_EQ(series["min_distance"][c].size(), n) << c;
  EXPECT_EQ(series["weighted_clearance"].size(), n);
  EXPECT_EQ(series["awareness"]["alice"].size(), n);
  EXPECT_EQ(series["awareness"]["bob"].size(), n);
  EXPECT_TRUE(series["contacts"].is_array());
  const auto& s = j["summary"];
  for (const char* key : {"min_clearance", "min_weighted_clearance", "max_awareness_deviation", "time_near_humans",
                          "contacts", "balloons", "tracking_rms", "goal_reached"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(nlohmann::json::parse(r.out), s);  // the summary is printed too
  EXPECT_TRUE(strayFiles({"plan.json", "SIM.json", "stdout", "stderr"}).empty());
}

// Issue 14: simulate plays the time-optimal trajectory along checked blends by default and
// rest to rest on request; SIM.json says which, and reports the plan's clearance, the bound on
// the commanded curve's and the executed arm's in the planned scene.
TEST_F(SimCli, TheTrajectoryIsTimeOptimalAlongCheckedBlendsOrRestToRest) {
  const std::string detour = safeplan::test::sourcePath("scenarios/detour.yaml");
  const std::string plan = (dir_ / "plan.json").string();
  ASSERT_EQ(run("plan " + detour + " --threads 1 --iterations 300 --time 60 --seed 1 --out " + plan).status, 0);
  const std::string out = (dir_ / "SIM.json").string();
  const auto simulate = [&](const std::string& extra) {
    const RunResult r = run("simulate " + detour + " --plan " + plan + " --out " + out + extra);
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(slurp(out));
  };
  const auto blended = simulate("");
  EXPECT_EQ(blended["settings"]["trajectory"], "time-optimal");
  EXPECT_EQ(blended["settings"]["max_deviation"], 0.05);
  EXPECT_EQ(blended["settings"]["blend_margin"], 0.005);
  const auto& b = blended["summary"];
  const double planned = nlohmann::json::parse(slurp(plan))["cost"]["weighted_clearance"].get<double>();
  EXPECT_DOUBLE_EQ(b["plan_weighted_clearance"].get<double>(), planned);
  EXPECT_GE(b["trajectory_weighted_clearance"].get<double>(), planned - 0.005);
  EXPECT_GE(b["executed_weighted_clearance"].get<double>(), planned - 0.005);
  EXPECT_GT(b["blends"]["count"].get<int>(), 0);
  EXPECT_EQ(blended["series"]["executed_weighted_clearance"].size(), blended["series"]["t"].size());
  const auto rest = simulate(" --trajectory rest-to-rest");
  EXPECT_EQ(rest["settings"]["trajectory"], "rest-to-rest");
  EXPECT_EQ(rest["summary"]["blends"]["count"], 0);
  EXPECT_LT(b["trajectory_duration"].get<double>(), rest["summary"]["trajectory_duration"].get<double>());
  const auto none = simulate(" --max-deviation 0");
  EXPECT_EQ(none["summary"]["blends"]["count"], 0) << "no deviation: the arm stops at every waypoint";
  for (const std::string bad : {" --trajectory smooth", " --blend-margin -1", " --max-deviation 2"}) {
    fs::remove(out);
    const RunResult r = run("simulate " + detour + " --plan " + plan + " --out " + out + bad);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find(bad.substr(1, bad.find(' ', 1) - 1)), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
}

TEST_F(SimCli, WritesFramesAtTheRateAndSizeAndAVideo) {
  const std::string plan = writePlan("plan.json", R"({"joint_names": )" + kNames + R"(, "path": [)" + kStart + "," + kGoal + "]}");
  const fs::path frames = dir_ / "frames";
  const RunResult r = run("simulate " + safeplan::test::sourcePath("scenarios/balloons.yaml") + " --plan " + plan +
                          " --out " + (dir_ / "SIM.json").string() + " --duration 0.4 --frames " + frames.string() +
                          " --fps 10 --size 160x120");
  ASSERT_EQ(r.status, 0) << r.err;
  // Frames at t = 0, 0.1, ..., 0.4 s.
  for (int k = 0; k < 5; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    const std::string png = slurp(frames / name);
    ASSERT_GT(png.size(), 24u) << name;
    EXPECT_EQ(png.substr(1, 3), "PNG") << name;
    // IHDR: width and height, big-endian, at bytes 16 and 20.
    const auto be32 = [&](std::size_t at) {
      return (std::uint32_t(std::uint8_t(png[at])) << 24) | (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
             (std::uint32_t(std::uint8_t(png[at + 2])) << 8) | std::uint32_t(std::uint8_t(png[at + 3]));
    };
    EXPECT_EQ(be32(16), 160u);
    EXPECT_EQ(be32(20), 120u);
  }
  EXPECT_FALSE(fs::exists(frames / "frame_00005.png"));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"]["count"], 5);
  if (std::system("command -v ffmpeg >/dev/null 2>&1") == 0) {
    EXPECT_GT(fs::file_size(frames / "video.mp4"), 0u);
    EXPECT_EQ(j["frames"]["video"], (frames / "video.mp4").string());
  }
}

TEST_F(SimCli, RendersOneFrame) {
  const std::string out = (dir_ / "frame.png").string();
  const RunResult r = run("render " + safeplan::test::sourcePath("scenarios/balloons.yaml") + " --t 0.1 --size 200x100 --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(out).substr(1, 3), "PNG");
  const RunResult bad = run("render " + safeplan::test::sourcePath("scenarios/balloons.yaml") + " --size 200by100 --out " + out);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--size"), std::string::npos) << bad.err;
}

// Both arms (scenarios/both_arms.yaml): `safeplan plan`'s PLAN.json simulated by `safeplan
// simulate`: every one of the 14 joints driven from the start to the goal, recorded in the
// series, and the awareness reported per gripper as well as the worst. The straight path
// goes through balloon_near and balloon_left (0.11 m deep); 600 iterations (seed 1 found its
// first solution at iteration 383 with the 0.4 rad step of before issue 15).
TEST_F(SimCli, BothArmsPlanIsExecutedWithEveryJointAndBothGrippers) {
  const std::string both = safeplan::test::sourcePath("scenarios/both_arms.yaml");
  const safeplan::Scenario sc = safeplan::loadScenario(both);
  ASSERT_EQ(sc.scene.group->dof(), 14u);
  const std::string plan = (dir_ / "plan.json").string();
  const RunResult p = run("plan " + both + " --threads 1 --iterations 600 --time 60 --seed 1 --out " + plan);
  ASSERT_EQ(p.status, 0) << p.err;
  const std::string out = (dir_ / "SIM.json").string();
  const RunResult r = run("simulate " + both + " --plan " + plan + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["joint_names"].get<std::vector<std::string>>(), sc.scene.group->jointNames());
  EXPECT_EQ(j["settings"]["tips"], nlohmann::json({"right_gripper", "left_gripper"}));
  const auto& series = j["series"];
  const std::size_t n = series["t"].size();
  ASSERT_GT(n, 240u);
  const auto& q = series["q"];
  ASSERT_EQ(q.size(), n);
  for (std::size_t i = 0; i < 14; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    const std::string& name = sc.scene.group->jointNames()[i];
    EXPECT_NEAR(q.front()[i].get<double>(), sc.start[e], 1e-3) << name;
    EXPECT_NEAR(q.back()[i].get<double>(), sc.goal.joints[e], 0.02) << name;  // the goal tolerance
    double lo = 1e9, hi = -1e9;
    for (const auto& row : q) lo = std::min(lo, row[i].get<double>()), hi = std::max(hi, row[i].get<double>());
    EXPECT_GE(hi - lo, std::abs(sc.goal.joints[e] - sc.start[e]) - 0.02) << name << " did not move its way";
  }
  for (const char* tip : {"right_gripper", "left_gripper"}) EXPECT_EQ(series["awareness_per_tip"][tip].size(), n) << tip;
  const auto& s = j["summary"];
  EXPECT_TRUE(s["goal_reached"].get<bool>());
  const auto& per_tip = s["max_awareness_deviation_per_tip"];
  ASSERT_EQ(per_tip.size(), 2u);
  EXPECT_DOUBLE_EQ(s["max_awareness_deviation"].get<double>(),
                   std::max(per_tip["right_gripper"].get<double>(), per_tip["left_gripper"].get<double>()));
  // The left gripper is seen worse at both ends (the scenario's comment: alice, 1.09 and 0.82
  // rad against 0.58 and 0.43; in the simulation bob has turned by the end), whatever path
  // the planner takes between them: each tip's series is that tip's.
  const auto& left = series["awareness_per_tip"]["left_gripper"];
  const auto& right = series["awareness_per_tip"]["right_gripper"];
  EXPECT_GT(left.front().get<double>(), right.front().get<double>() + 0.1);
  EXPECT_GT(left.back().get<double>(), right.back().get<double>() + 0.1);
  EXPECT_GE(per_tip["left_gripper"].get<double>(), left.front().get<double>());
}

// Both arms driven into their balloons at once (a plan of three waypoints written here):
// SIM.json's contacts have each arm's, in the series and in the summary.
TEST_F(SimCli, BothArmsContactsAreEachRecorded) {
  const std::string both = safeplan::test::sourcePath("scenarios/both_arms.yaml");
  const safeplan::Scenario sc = safeplan::loadScenario(both);
  const safeplan::JointGroup& group = *sc.scene.group;
  Eigen::VectorXd into = sc.start;
  for (const std::string side : {"right", "left"}) {
    const safeplan::JointGroup arm(*sc.scene.robot, "base", {side + "_gripper"});
    safeplan::GroupKinematics fk(*sc.scene.robot, arm, sc.reference);
    safeplan::PoseGoal goal;
    goal.tip_link = sc.scene.robot->linkIndex(side + "_gripper");
    const std::string balloon = side == "right" ? "balloon_near" : "balloon_left";
    for (const auto& o : sc.scene.obstacles) {
      if (o.name == balloon) goal.root_T_tip.translation() = o.root_T_obstacle.translation();
    }
    goal.position_tolerance = 0.01;
    goal.orientation_tolerance = 4.0;  // any orientation
    Eigen::VectorXd seed(7);
    for (std::size_t k = 0; k < 7; ++k) seed[static_cast<Eigen::Index>(k)] = sc.start[group.indexOf(arm.jointNames()[k])];
    const auto q = safeplan::solveIk(goal, fk, seed.data());
    ASSERT_TRUE(q.has_value()) << side;
    for (std::size_t k = 0; k < 7; ++k) into[group.indexOf(arm.jointNames()[k])] = (*q)[static_cast<Eigen::Index>(k)];
  }
  const auto row = [](const Eigen::VectorXd& v) {
    return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
  };
  const std::string plan =
      writePlan("plan.json", nlohmann::json{{"joint_names", group.jointNames()}, {"path", {row(sc.start), row(into), row(sc.start)}}}.dump());
  const std::string out = (dir_ / "SIM.json").string();
  const RunResult r = run("simulate " + both + " --plan " + plan + " --out " + out + " --duration 5");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out));
  const auto arms = [](const nlohmann::json& contacts, const char* other_key) {
    std::set<std::string> seen;  // "right/balloon_near", ...
    for (const auto& c : contacts) {
      const std::string link = c["link"].get<std::string>(), other = c[other_key].get<std::string>();
      // The arm's links are right_* and left_*, its gripper's fingers r_gripper_* and l_gripper_*.
      const bool right = link.rfind("right_", 0) == 0 || link.rfind("r_gripper_", 0) == 0;
      const bool left = link.rfind("left_", 0) == 0 || link.rfind("l_gripper_", 0) == 0;
      seen.insert(std::string(right ? "right" : left ? "left" : link) + "/" + other);
    }
    return seen;
  };
  for (const auto& seen : {arms(j["series"]["contacts"], "part"), arms(j["summary"]["contacts"], "part")}) {
    EXPECT_TRUE(seen.count("right/balloon_near")) << "no right-arm contact with balloon_near";
    EXPECT_TRUE(seen.count("left/balloon_left")) << "no left-arm contact with balloon_left";
  }
  EXPECT_EQ(j["summary"]["contact_count"].get<std::size_t>(), j["summary"]["contacts"].size());
}

// Both arms rendered by `safeplan render` at two times of the plan: frames written, and the
// arms have moved between them. (600 iterations, as in BothArmsPlanIsExecutedWithEveryJointAndBothGrippers.)
TEST_F(SimCli, BothArmsRenderWritesFramesThatShowTheArmsMoving) {
  const std::string both = safeplan::test::sourcePath("scenarios/both_arms.yaml");
  const std::string plan = (dir_ / "plan.json").string();
  ASSERT_EQ(run("plan " + both + " --threads 1 --iterations 600 --time 60 --seed 1 --out " + plan).status, 0);
  std::vector<std::string> frames;
  for (const char* t : {"0", "4"}) {
    const std::string png = (dir_ / (std::string("frame-") + t + ".png")).string();
    const RunResult r = run("render " + both + " --plan " + plan + " --t " + t + " --size 160x120 --out " + png);
    ASSERT_EQ(r.status, 0) << r.err;
    frames.push_back(slurp(png));
    ASSERT_GT(frames.back().size(), 24u);
    EXPECT_EQ(frames.back().substr(1, 3), "PNG");
  }
  EXPECT_NE(frames[0], frames[1]) << "the same picture at 0 s and at 4 s";
  const fs::path dir = dir_ / "frames";
  const RunResult r = run("simulate " + both + " --plan " + plan + " --out " + (dir_ / "SIM.json").string() +
                          " --duration 1 --fps 2 --size 80x60 --frames " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"frame_00000.png", "frame_00001.png", "frame_00002.png"}) {
    EXPECT_EQ(slurp(dir / name).substr(1, 3), "PNG") << name;
  }
}

struct BadPlan {
  const char* name;
  std::string text;
  const char* field;
  const char* says;
};

// gtest prints a parameter with this (and not as a dump of its bytes).
void PrintTo(const BadPlan& c, std::ostream* os) { *os << c.name; }

class SimCliBadPlan : public SimCli, public ::testing::WithParamInterface<BadPlan> {};

TEST_P(SimCliBadPlan, NamesTheFileAndTheFieldAndWritesNothing) {
  const BadPlan& c = GetParam();
  const std::string plan = writePlan("plan.json", c.text);
  const std::string out = (dir_ / "SIM.json").string();
  std::ofstream(out) << "previous run";
  const RunResult r = run("simulate " + safeplan::test::sourcePath("scenarios/balloons.yaml") + " --plan " + plan +
                          " --out " + out);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(plan), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(std::string(c.field) + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out), "previous run");  // not touched
  EXPECT_TRUE(strayFiles({"plan.json", "SIM.json", "stdout", "stderr"}).empty());
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SimCliBadPlan,
    ::testing::Values(
        BadPlan{"unknown_joint",
                R"({"joint_names": ["right_s0","right_s1","right_e0","right_e1","right_w0","right_w1","right_w9"], "path": [)" +
                    kStart + "]}",
                "joint_names[6]", "unknown joint 'right_w9'"},
        BadPlan{"wrong_length", R"({"joint_names": )" + kNames + R"(, "path": [)" + kStart + ", [0.1, 0.2]]}", "path[1]",
                "expected a list of 7 joint values"},
        BadPlan{"out_of_limits",
                R"({"joint_names": )" + kNames + R"(, "path": [)" + kStart +
                    ", " + kStartOutOfLimits + "]}",
                "path[1][3]", "outside its limits"},
        BadPlan{"missing_path", R"({"joint_names": )" + kNames + "}", "path", "missing"},
        BadPlan{"not_the_start", R"({"joint_names": )" + kNames + R"(, "path": [)" + kGoal + "]}", "path[0]",
                "not the scenario's start"},
        BadPlan{"malformed", "{\"joint_names\": [", "plan.json", "malformed JSON"}),
    [](const ::testing::TestParamInfo<BadPlan>& info) { return std::string(info.param.name); });

}  // namespace
