// safeplan simulate end to end: SIM.json written whole (series and summary) or not at all,
// and a bad plan file is one error naming the file and the field, exit status 2.
#include <gtest/gtest.h>

#include <ostream>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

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
const std::string kStart = "[0.187764,-0.974003,0.799217,2.16558,-2.17295,0.749765,-1.38327]";
const std::string kGoal = "[-0.482604,0.110577,2.32471,0.0406302,-1.06678,0.868917,0.74015]";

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
                    ", [0.187764,-0.974003,0.799217,2.9,-2.17295,0.749765,-1.38327]]}",
                "path[1][3]", "outside its limits"},
        BadPlan{"missing_path", R"({"joint_names": )" + kNames + "}", "path", "missing"},
        BadPlan{"not_the_start", R"({"joint_names": )" + kNames + R"(, "path": [)" + kGoal + "]}", "path[0]",
                "not the scenario's start"},
        BadPlan{"malformed", "{\"joint_names\": [", "plan.json", "malformed JSON"}),
    [](const ::testing::TestParamInfo<BadPlan>& info) { return std::string(info.param.name); });

}  // namespace
