// Hostile input through the tool (issue 13): the reproductions a fuzzing session found, each
// one a bad input that once crashed, hung or printed more than one line. Each case: exit
// status 2 (or success where the input is good but odd), one line on stderr naming the file
// and the line or field, and no output passed off as complete.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "cli_support.hpp"
#include "input_support.hpp"
#include "safeplan/base/error.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

namespace fs = std::filesystem;
using test::expectBadInput;
using test::run;
using test::RunResult;
using test::TempDir;

// A copy of a shipped scenario that loads from anywhere (its URDF named by absolute path),
// with `edit` applied to its text.
std::string scenarioCopy(const TempDir& dir, const std::string& name, const std::string& scenario,
                         const std::function<void(std::string&)>& edit = {}) {
  std::string text = test::slurp(test::sourcePath("scenarios/" + scenario));
  const std::string key = "urdf: robots/";
  const std::size_t at = text.find(key);
  if (at == std::string::npos) ADD_FAILURE() << scenario << " has no relative robot.urdf";
  text.replace(at, key.size(), "urdf: " + test::sourcePath("scenarios/robots/"));
  if (edit) edit(text);
  return dir.write(name, text);
}

// One line on stderr, and no control byte or invalid UTF-8 in it.
void expectOnePrintableLine(const RunResult& r) {
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(printableLine(r.err.substr(0, r.err.size() - 1)) + "\n", r.err);
}

// The first 1-based line of `text` that holds `what`.
int lineOf(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  return at == std::string::npos ? 0 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// Item 1: yaml-cpp's "bad conversion" escaped as an internal error (exit 1, once an abort).
TEST(HostileInput, AListOrAMapAsAKeyIsOneErrorNamingItsLine) {
  TempDir dir;
  const std::string top = scenarioCopy(dir, "top.yaml", "balloons.yaml", [](std::string& t) { t += "? [a, b]\n: 1\n"; });
  const std::string text = test::slurp(top);
  expectBadInput("plan " + top + " --out " + (dir.path() / "p.json").string(),
                 top + ":" + std::to_string(lineOf(text, "? [a, b]")) + ":", "expected a text key, found a list");
  const std::string nested = scenarioCopy(dir, "nested.yaml", "balloons.yaml", [](std::string& t) {
    t.replace(t.find("\ngoal:\n"), 7, "\ngoal:\n  ? {right_s0: 1}\n  : 2\n");
  });
  expectBadInput("distance " + nested, nested + ":", "goal: expected a text key, found a map");
  EXPECT_FALSE(fs::exists(dir.path() / "p.json"));
}

// Item 2: nlohmann::json throws on invalid UTF-8 when it writes, after the work is done.
TEST(HostileInput, InvalidUtf8InANameOrAFileNameIsWrittenAsValidJson) {
  TempDir dir;
  const std::string odd = scenarioCopy(dir, "odd.yaml", "balloons.yaml", [](std::string& t) {
    for (std::size_t at; (at = t.find("balloon_near")) != std::string::npos;) t.replace(at, 12, "\xff\xfe");
  });
  const RunResult d = run("distance " + odd);
  ASSERT_EQ(d.status, 0) << d.err;
  const nlohmann::json report = nlohmann::json::parse(d.out);  // strict: throws on invalid UTF-8
  EXPECT_NE(report.dump().find("\xef\xbf\xbd"), std::string::npos) << "the name's bytes, each as U+FFFD";

  const std::string named = scenarioCopy(dir, "x\xff.yaml", "detour.yaml");
  const std::string plan = (dir.path() / "p.json").string();
  const RunResult p = run("plan '" + named + "' --iterations 300 --threads 1 --seed 1 --out " + plan);
  ASSERT_EQ(p.status, 0) << p.err;
  const nlohmann::json written = nlohmann::json::parse(test::slurp(plan));
  EXPECT_NE(written.at("scenario").get<std::string>().find("x\xef\xbf\xbd.yaml"), std::string::npos);
}

// Item 3: a directory opens as a stream on Linux and then throws std::ios_base::failure.
TEST(HostileInput, ADirectoryWhereAFileIsExpectedIsBadInput) {
  TempDir dir;
  const std::string folder = dir.path().string();
  const std::string scenario = scenarioCopy(dir, "s.yaml", "balloons.yaml");
  const std::string out = (dir.path() / "o").string();
  for (const std::string& args :
       {"plan " + folder + " --out " + out, "distance " + folder, "fk " + folder,
        "awareness-grid " + folder + " --out " + out, "clearance " + folder + " --from right_s0=0 --to right_s0=0.1",
        "cost " + scenario + " --path " + folder, "simulate " + scenario + " --plan " + folder + " --out " + out,
        "batch " + folder + " --out " + out}) {
    SCOPED_TRACE(args);
    expectBadInput(args, folder + ": is not a regular file but a directory", "expected");
  }
  EXPECT_FALSE(fs::exists(out));
}

// Item 4: a number beyond double in PLAN.json threw nlohmann's out_of_range, not a parse error.
TEST(HostileInput, ANumberBeyondDoubleInAPlanIsBadInput) {
  TempDir dir;
  const std::string scenario = scenarioCopy(dir, "d.yaml", "detour.yaml");
  const std::string plan = (dir.path() / "p.json").string();
  ASSERT_EQ(run("plan " + scenario + " --iterations 300 --threads 1 --seed 1 --out " + plan).status, 0);
  std::string text = test::slurp(plan);
  const std::size_t row = text.find("\"path\"");
  ASSERT_NE(row, std::string::npos);
  const std::size_t number = text.find_first_of("-0123456789", text.find('[', text.find('[', row) + 1));
  text.insert(number, "1e400");  // the first joint value of the first waypoint, now 1e400...
  const std::string huge = dir.write("huge.json", text);
  expectBadInput("cost " + scenario + " --path " + huge, huge + ": malformed JSON", "1e400");
  expectBadInput("simulate " + scenario + " --plan " + huge + " --out " + (dir.path() / "s.json").string(),
                 huge + ": malformed JSON", "1e400");
  EXPECT_FALSE(fs::exists(dir.path() / "s.json"));
}

// Item 16: user text went into messages raw, a newline in a key made two lines.
TEST(HostileInput, ControlCharactersInAKeyAreEscapedInItsOneLine) {
  TempDir dir;
  const std::string path = scenarioCopy(dir, "nl.yaml", "balloons.yaml", [](std::string& t) {
    t.replace(t.find("robot:\n"), 7, "robot:\n  \"ur\\ndf\\u0007\": 1\n");
  });
  const RunResult r = run("plan " + path + " --out " + (dir.path() / "p.json").string());
  EXPECT_EQ(r.status, 2);
  expectOnePrintableLine(r);
  EXPECT_NE(r.err.find("robot.ur\\ndf\\x07: unknown key"), std::string::npos) << r.err;
}

// Item 18: CLI11 added "Run with --help for more information." as a second line.
TEST(HostileInput, EveryOptionErrorIsOneLine) {
  const std::string balloons = test::sourcePath("scenarios/balloons.yaml");
  for (const std::string& args : {"plan " + balloons + " --bogus --out x.json", "plan " + balloons + " --time abc --out x.json",
                                  "plan " + balloons, std::string("nosuchcommand"), std::string("cost")}) {
    SCOPED_TRACE(args);
    const RunResult r = run(args);
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(r.out.empty()) << r.out;
    expectOnePrintableLine(r);
    EXPECT_EQ(r.err.rfind("error: command line: ", 0), 0u) << r.err;
  }
  EXPECT_FALSE(fs::exists("x.json"));
}


// Items 7, 10, 11, 12 and 20: values that crashed (a thousand threads), hung (a range of a
// micrometre, an accuracy of a nanometre, a frame at 1e300 s), wrapped (-1 as 2^64 - 1) or
// were taken silently (NaN) are one error naming the option, before any work.
TEST(HostileInput, OutOfRangeOptionValuesAreOneErrorBeforeAnyWork) {
  TempDir dir;
  const std::string scenario = scenarioCopy(dir, "d.yaml", "detour.yaml");
  const std::string plan = (dir.path() / "p.json").string();
  ASSERT_EQ(run("plan " + scenario + " --iterations 300 --threads 1 --seed 1 --out " + plan).status, 0);
  const std::string out = (dir.path() / "out").string();
  const std::string planning = "plan " + scenario + " --iterations 30 --out " + out;
  const std::pair<std::string, std::string> cases[] = {
      {planning + " --threads 1000", "--threads"},
      {planning + " --range 1e-6", "--range"},
      {planning + " --range nan", "--range"},
      {planning + " --seed -1", "--seed"},
      {planning + " --iterations -1", "--iterations"},
      {planning + " --target-clearance -5", "--target-clearance"},
      {planning + " --target-clearance nan", "--target-clearance"},
      {"cost " + scenario + " --path " + plan + " --epsilon 1e-9", "--epsilon"},
      {"clearance " + scenario + " --from right_s0=0 --to right_s0=0.1 --epsilon inf", "--epsilon"},
      {"render " + scenario + " --t 1e300 --out " + out, "--t"},
      {"render " + scenario + " --t nan --out " + out, "--t"},
      {"simulate " + scenario + " --plan " + plan + " --duration nan --out " + out, "--duration"},
      {"simulate " + scenario + " --plan " + plan + " --control-rate nan --out " + out, "--control-rate"},
  };
  for (const auto& [args, option] : cases) {
    SCOPED_TRACE(args);
    expectBadInput(args, "command line: " + option + ":", "expected");
  }
  EXPECT_FALSE(fs::exists(out));
}

// Item 8: the 20-million-point cap of awareness-grid overflowed in integers and let a grid of
// 4e9 x 4e9 points through (a hang); infinities and a spacing of 1e-300 must stop it too.
TEST(HostileInput, AnAwarenessGridBeyondItsCapIsOneError) {
  TempDir dir;
  const std::string scenario = scenarioCopy(dir, "c.yaml", "crossing.yaml");
  const std::string out = (dir.path() / "g.csv").string();
  const std::string grid = "awareness-grid " + scenario + " --out " + out;
  expectBadInput(grid + " --resolution 2.3283064368099e-10 --min 0 0 0 --max 1 1 1e-12", "--resolution",
                 "more than 20 million points");
  expectBadInput(grid + " --resolution 1e-300", "--resolution", "more than 20 million points");
  expectBadInput(grid + " --resolution inf", "--resolution", "finite spacing");
  expectBadInput(grid + " --max inf 2 inf", "--max", "finite coordinates");
  EXPECT_FALSE(fs::exists(out));
}

// Item 20: a tip given twice loaded and planned.
TEST(HostileInput, ATipGivenTwiceIsOneErrorNamingIt) {
  TempDir dir;
  const std::string path = scenarioCopy(dir, "t.yaml", "detour.yaml", [](std::string& t) {
    t.replace(t.find("tips: [right_gripper]"), 21, "tips: [right_gripper, right_gripper]");
  });
  expectBadInput("plan " + path + " --out " + (dir.path() / "p.json").string(), path + ":",
                 "robot.tips[1]: tip 'right_gripper' is given twice");
  EXPECT_FALSE(fs::exists(dir.path() / "p.json"));
}

// The primitive Baxter (no meshes, so it loads from a temporary folder) with `edit` applied,
// beside a copy of its exemptions; returns the URDF's path.
std::string primitiveBaxter(const TempDir& dir, const std::function<void(std::string&)>& edit) {
  const std::string robots = test::sourcePath("scenarios/robots/baxter/");
  std::string urdf = test::slurp(robots + "baxter_primitive.urdf");
  edit(urdf);
  dir.write("baxter_primitive.self_collision.yaml", test::slurp(robots + "baxter_primitive.self_collision.yaml"));
  return dir.write("baxter_primitive.urdf", urdf);
}

void replaceFirst(std::string& text, const std::string& what, const std::string& with) {
  const std::size_t at = text.find(what);
  ASSERT_NE(at, std::string::npos) << what;
  text.replace(at, what.size(), with);
}

// Item 6: the URDF's links were walked recursively; a 10,000-link chain overflowed the stack.
TEST(HostileInput, ATenThousandLinkChainLoads) {
  TempDir dir;
  std::ostringstream urdf;
  constexpr int kLinks = 10000;
  urdf << "<?xml version=\"1.0\"?>\n<robot name=\"chain\">\n<link name=\"l0\"/>\n";
  for (int i = 1; i <= kLinks; ++i) {
    urdf << "<link name=\"l" << i << "\"/>\n<joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"l" << i - 1
         << "\"/><child link=\"l" << i << "\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"0 0 1\"/>"
         << "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n";
  }
  urdf << "</robot>\n";
  const RunResult r = run("fk " + dir.write("chain.urdf", urdf.str()));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json links = nlohmann::json::parse(r.out).at("links");
  EXPECT_EQ(links.size(), static_cast<std::size_t>(kLinks + 1));
  // All joints at 0: link i sits i centimetres up the z axis.
  const std::string last = "l10000";  // l + kLinks (not concatenated: GCC 12 reports a false -Wrestrict)
  EXPECT_NEAR(links.at(last).at("position")[2].get<double>(), 0.01 * kLinks, 1e-6);
}

// Item 21: URDF dynamics were not checked; a negative damping or a NaN inertia made simulate
// exit 0 with goal errors of tens of radians.
TEST(HostileInput, BadUrdfDynamicsAreOneErrorNamingTheJointOrLink) {
  // (edit, what the message names, what it says)
  const std::array<std::array<std::string, 4>, 5> cases{{
      {"<dynamics damping=\"0.7\"", "<dynamics damping=\"-100\"", "joint 'head_pan'", "damping >= 0"},
      {"velocity=\"1.5\"", "velocity=\"-1\"", "joint 'right_s0'", "velocity limit >= 0"},
      {"<mass value=\"0.0001\"", "<mass value=\"-1\"", "link 'base' inertial", "mass >= 0"},
      // urdfdom itself refuses NaN here, logs it, and returned a model with 0 in its place.
      {"<inertia ixx=\"1e-08\"", "<inertia ixx=\"nan\"", "invalid URDF", "inertia"},
      {"<mass value=\"0.0001\"", "<mass value=\"nan\"", "invalid URDF", "mass"},
  }};
  for (const auto& [from, to, names, says] : cases) {
    SCOPED_TRACE(to);
    TempDir dir;
    const std::string urdf = primitiveBaxter(dir, [&](std::string& t) { replaceFirst(t, from, to); });
    expectBadInput("fk " + urdf, names, says);
    expectBadInput("fk " + urdf, urdf + ":", says);
  }
}

// Item 12: a URDF velocity limit of 1e-300 made simulate run forever.
TEST(HostileInput, APlanThatWouldTakeLongerThanAnHourToExecuteIsRefused) {
  TempDir dir;
  const std::string scenario = scenarioCopy(dir, "d.yaml", "detour.yaml");
  const std::string plan = (dir.path() / "p.json").string();
  ASSERT_EQ(run("plan " + scenario + " --iterations 300 --threads 1 --seed 1 --out " + plan).status, 0);
  const std::string urdf = primitiveBaxter(dir, [](std::string& t) { replaceFirst(t, "velocity=\"1.5\"", "velocity=\"1e-300\""); });
  const std::string slow = scenarioCopy(dir, "slow.yaml", "detour.yaml", [&](std::string& t) {
    const std::string baxter = test::sourcePath("scenarios/robots/baxter/baxter.urdf");
    replaceFirst(t, baxter, urdf);
  });
  const std::string out = (dir.path() / "s.json").string();
  expectBadInput("simulate " + slow + " --plan " + plan + " --out " + out, plan + ": path:", "at most 3600 s");
  EXPECT_FALSE(fs::exists(out));
}

// Item 9: an awareness resolution of a nanometre made plan --time 0.5 run past 40 s.
TEST(HostileInput, AnAwarenessResolutionBelowAMillimetreIsOneErrorNamingTheField) {
  TempDir dir;
  const std::string path = scenarioCopy(dir, "r.yaml", "crossing.yaml", [](std::string& t) {
    replaceFirst(t, "resolution: 0.02}", "resolution: 1e-9}");
  });
  expectBadInput("plan " + path + " --time 0.5 --out " + (dir.path() / "p.json").string(), path + ":",
                 "awareness.resolution: expected a distance [m] of at least 0.001");
  EXPECT_FALSE(fs::exists(dir.path() / "p.json"));
}

// Item 18: BIT* renamed itself with a two-line OMPL warning on every successful plan.
TEST(HostileInput, ABaselinePlannerPrintsNoWarningOnSuccess) {
  TempDir dir;
  const std::string scenario = scenarioCopy(dir, "d.yaml", "detour.yaml");
  const RunResult r = run("plan " + scenario + " --planner bitstar --iterations 50 --threads 1 --seed 1 --out " +
                          (dir.path() / "p.json").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

// Item 15: a kill between writing and renaming left ".P.json.tmpPID" for ever. The next
// writer of the same target removes those of dead processes, and only those.
TEST(HostileInput, TemporariesOfDeadProcessesAreRemovedByTheNextWriter) {
  TempDir dir;
  const std::string scenario = scenarioCopy(dir, "d.yaml", "detour.yaml");
  const std::string dead = dir.write(".p.json.tmp2147483646", "partial");  // above any pid_max
  const std::string live = dir.write(".p.json.tmp" + std::to_string(::getppid()), "someone else's");
  const std::string other = dir.write(".q.json.tmp2147483646", "another target's");
  const RunResult r = run("plan " + scenario + " --iterations 60 --threads 1 --seed 1 --out " + (dir.path() / "p.json").string());
  EXPECT_TRUE(r.status == 0 || r.status == 3) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "p.json"));
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
}

// Found by fuzz_batch: a path longer than the system allows made std::filesystem throw out
// of the batch and scenario readers (an internal error, exit 1).
TEST(HostileInput, APathTooLongForTheSystemIsBadInput) {
  TempDir dir;
  const std::string name(5000, 'n');
  const std::string batch = dir.write("b.yaml", "name: b\nscenarios: [" + name + ".yaml]\nruns: 1\nbudget: {iterations: 10}\n"
                                                "configurations:\n  - {name: a}\n");
  expectBadInput("batch " + batch + " --out " + (dir.path() / "out").string(), batch + ":2: scenarios[0]", "does not exist");
  const std::string scenario = scenarioCopy(dir, "s.yaml", "detour.yaml", [&](std::string& t) {
    replaceFirst(t, test::sourcePath("scenarios/robots/baxter/baxter.urdf"), name + ".urdf");
  });
  expectBadInput("distance " + scenario, scenario + ":", "robot.urdf: URDF file");
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

}  // namespace
}  // namespace safeplan
