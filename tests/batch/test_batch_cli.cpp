// safeplan batch, batch merge, batch replay (issue 11): what a user of the harness relies
// on — every run recorded once, whole, in a database OMPL's tools read; the same results
// with any number of workers and shards; a kill loses nothing; a crash fails one run only.
#include <cmath>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "batch_support.hpp"
#include "cli_support.hpp"

namespace safeplan::test {
namespace {

using nlohmann::json;

// The batch command started as its own process group (to kill it and its workers at once).
/// `safeplan ARGS...` started in a process group of its own, output to /dev/null.
inline pid_t spawnGroup(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    std::vector<char*> argv;
    std::string cli = SAFEPLAN_CLI;
    argv.push_back(cli.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execv(SAFEPLAN_CLI, argv.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: no race with the child's own call
  return pid;
}

const std::string kParser = std::string(SAFEPLAN_SOURCE_DIR) + "/../shared/reference/ompl/parse_log.py";

bool sameValue(const std::optional<std::string>& a, const std::optional<std::string>& b) {
  if (!a || !b) return !a && !b;
  if (*a == *b) return true;
  try {
    const double x = std::stod(*a), y = std::stod(*b);
    return std::abs(x - y) <= 1e-12 * std::max(1.0, std::max(std::abs(x), std::abs(y)));
  } catch (const std::exception&) {
    return false;
  }
}

TEST(BatchCli, SmokeBatchRecordsEveryRunAndOmplsParserReadsTheSameFromTheLog) {
  TempDir dir("smoke");
  const std::string out = dir / "out";
  const auto r = run("batch " + std::string(SAFEPLAN_SOURCE_DIR) + "/scenarios/batches/smoke.yaml --out " + out);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const std::string db = out + "/results.db";
  EXPECT_EQ(*query(db, "PRAGMA integrity_check")[0][0], "ok");
  // 3 samples x 5 configurations, each once, every one solved or unsolved (a result).
  EXPECT_EQ(*query(db, "SELECT count(*), count(DISTINCT run) FROM safeplan_runs")[0][0], "15");
  EXPECT_EQ(*query(db, "SELECT count(*) FROM runs")[0][0], "15");
  EXPECT_EQ(*query(db, "SELECT count(*) FROM safeplan_runs WHERE status NOT IN ('solved', 'unsolved')")[0][0], "0");
  // Every solved run was simulated; the first sample of each configuration was rendered.
  EXPECT_EQ(*query(db, "SELECT count(*) FROM runs WHERE solved = 1 AND sim_goal_reached IS NULL")[0][0], "0");
  for (const auto& row : query(db, "SELECT frames FROM safeplan_runs WHERE sample = 1")) {
    ASSERT_TRUE(row[0]);
    EXPECT_TRUE(fs::exists(out + "/" + *row[0] + "/frame_00000.png")) << *row[0];
  }
  EXPECT_EQ(*query(db, "SELECT count(*) FROM safeplan_runs WHERE sample > 1 AND frames IS NOT NULL")[0][0], "0");
  // The baselines have timelines in the bi-objective cost too (OMPL's intermediate solutions).
  EXPECT_NE(*query(db, "SELECT count(*) FROM progress p JOIN safeplan_runs r ON r.run = p.runid WHERE "
                       "r.configuration = 'rrtstar' AND p.best_weighted_clearance IS NOT NULL")[0][0],
            "0");

  // Every solved run of BiRRTStar has its cost profile (Fig. 16) and its cost from the goal.
  EXPECT_EQ(*query(db, "SELECT count(*) FROM runs r JOIN safeplan_runs s ON s.run = r.id WHERE r.solved = 1 AND "
                       "s.configuration != 'rrtstar' AND (r.id NOT IN (SELECT run FROM safeplan_profile) OR "
                       "r.goal_side_weighted_clearance_layer2 IS NULL OR r.cpu_time IS NULL)")[0][0],
            "0");

  // OMPL's own parser on results.log gives the same runs and progress as results.db.
  const std::string parsed = dir / "parsed.db";
  ASSERT_EQ(std::system(("/usr/bin/python3 " + kParser + " " + parsed + " " + out + "/results.log >/dev/null").c_str()), 0);
  const Rows columns = query(parsed, "SELECT name FROM pragma_table_info('runs')");
  const Rows ours_columns = query(db, "SELECT name FROM pragma_table_info('runs')");
  ASSERT_EQ(columns, ours_columns);
  std::string list;
  for (const auto& c : columns) {
    if (*c[0] != "id" && *c[0] != "experimentid") list += (list.empty() ? "" : ", ") + *c[0];
  }
  const Rows theirs = query(parsed, "SELECT " + list + " FROM runs ORDER BY run");
  const Rows ours = query(db, "SELECT " + list + " FROM runs ORDER BY run");
  ASSERT_EQ(theirs.size(), 15u);
  ASSERT_EQ(theirs.size(), ours.size());
  for (std::size_t i = 0; i < ours.size(); ++i) {
    for (std::size_t j = 0; j < ours[i].size(); ++j) {
      EXPECT_TRUE(sameValue(ours[i][j], theirs[i][j]))
          << "run row " << i << " column " << *columns[j + 2][0] << ": " << ours[i][j].value_or("NULL") << " vs "
          << theirs[i][j].value_or("NULL");
    }
  }
  EXPECT_EQ(query(parsed, "SELECT name, settings FROM plannerConfigs ORDER BY id"),
            query(db, "SELECT name, settings FROM plannerConfigs ORDER BY id"));
  EXPECT_EQ(query(parsed, "SELECT name, runcount, hostname, seed, setup, cpuinfo FROM experiments"),
            query(db, "SELECT name, runcount, hostname, seed, setup, cpuinfo FROM experiments"));
  // Progress: the parser numbers runs in log order; map them back by the run property.
  const std::string progress =
      "SELECT r.run, p.time, p.best_cost, p.best_weighted_clearance, p.best_awareness, p.iterations, p.states "
      "FROM progress p JOIN runs r ON r.id = p.runid ORDER BY r.run, p.time";
  const Rows pt = query(parsed, progress), po = query(db, progress);
  ASSERT_EQ(pt.size(), po.size());
  ASSERT_GT(po.size(), 15u);
  for (std::size_t i = 0; i < po.size(); ++i) {
    for (std::size_t j = 0; j < po[i].size(); ++j) EXPECT_TRUE(sameValue(po[i][j], pt[i][j])) << "progress row " << i;
  }
}

// Both arms (scenarios/batches/both-arms-smoke.yaml on scenarios/both_arms.yaml): every run
// is of the 14-joint group, planned, simulated to the goal of both arms and rendered, the
// database says which end effectors its awareness figures are taken at, and plot-batch
// draws its figures.
TEST(BatchCli, BothArmsBatchRecordsFourteenJointRunsSimulatedAndRendered) {
  TempDir dir("both-arms");
  const std::string out = dir / "out";
  const auto r = run("batch " + std::string(SAFEPLAN_SOURCE_DIR) + "/scenarios/batches/both-arms-smoke.yaml --out " + out);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const std::string db = out + "/results.db";
  EXPECT_EQ(*query(db, "PRAGMA integrity_check")[0][0], "ok");
  // 2 samples x 3 configurations, each once, each a result (solved or not).
  EXPECT_EQ(*query(db, "SELECT count(*), count(DISTINCT run) FROM safeplan_runs")[0][0], "6");
  EXPECT_EQ(*query(db, "SELECT count(*) FROM safeplan_runs WHERE status NOT IN ('solved', 'unsolved')")[0][0], "0");
  const Rows solved = query(db, "SELECT s.run, s.plan, s.sim, r.sim_max_awareness, r.sim_goal_reached, s.frames, s.sample, "
                                "r.sim_self_contacts "
                                "FROM safeplan_runs s JOIN runs r ON r.id = s.run WHERE r.solved = 1");
  ASSERT_GE(solved.size(), 3u) << "at most half of the runs unsolved";
  const std::vector<std::string> tips = {"right_gripper", "left_gripper"};
  for (const auto& row : solved) {
    const std::string& id = *row[0];
    const json plan = json::parse(*row[1]);
    ASSERT_EQ(plan.at("joint_names").size(), 14u) << "run " << id;
    EXPECT_EQ(plan.at("tips"), json(tips)) << "run " << id;
    // The path rows in the database: all 14 joints, from both arms' start to their goal.
    const Rows path = query(db, "SELECT q FROM safeplan_path WHERE run = " + id + " ORDER BY i");
    ASSERT_GE(path.size(), 2u) << "run " << id;
    const json first = json::parse(*path.front()[0]), last = json::parse(*path.back()[0]);
    ASSERT_EQ(first.size(), 14u);
    ASSERT_EQ(last.size(), 14u);
    std::size_t moved = 0;
    for (std::size_t j = 0; j < 14; ++j) moved += std::abs(last[j].get<double>() - first[j].get<double>()) > 0.1;
    EXPECT_EQ(moved, 14u) << "run " << id << ": every joint of both arms goes from its start to its goal";
    EXPECT_FALSE(query(db, "SELECT 1 FROM safeplan_profile WHERE run = " + id).empty()) << "run " << id;
    // Simulated to the goal of both arms, the awareness the worst of the two grippers'.
    ASSERT_TRUE(row[2]) << "run " << id << " was not simulated";
    const json sim = json::parse(*row[2]);
    EXPECT_EQ(*row[4], "1") << "run " << id;
    ASSERT_TRUE(row[7]) << "run " << id << ": no self-contact count";  // one arm against the other
    EXPECT_EQ(std::stoul(*row[7]), sim.at("self_contacts").size()) << "run " << id;
    const json& per_tip = sim.at("max_awareness_deviation_per_tip");
    ASSERT_EQ(per_tip.size(), 2u);
    EXPECT_NEAR(std::stod(*row[3]), std::max(per_tip.at("right_gripper").get<double>(), per_tip.at("left_gripper").get<double>()),
                1e-12);
    if (*row[6] == "1") {
      ASSERT_TRUE(row[5]) << "run " << id << " (sample 1) was not rendered";
      EXPECT_TRUE(fs::exists(out + "/" + *row[5] + "/frame_00000.png")) << *row[5];
    }
  }
  EXPECT_GT(fs::file_size(out + "/results.log"), 0u);

  // tools/plot-batch on it: the figures its configurations allow, Fig. 16's profile along
  // the grippers' travel among them, and a report that names the end effectors.
  const std::string report = dir / "report";
  const std::string plot = std::string(SAFEPLAN_SOURCE_DIR) + "/tools/plot-batch " + out + " --out " + report +
                           " >" + dir / "plot.out" + " 2>&1";
  ASSERT_EQ(std::system(plot.c_str()), 0) << slurp(dir / "plot.out");
  for (const char* figure : {"fig12-costs.png", "fig13-improvement.png", "fig15-objectives.png", "fig16-profile.png",
                             "sim-metrics.png"}) {
    EXPECT_TRUE(fs::exists(report + "/" + figure)) << figure << " not drawn:\n" << slurp(dir / "plot.out");
  }
  const std::string md = slurp(report + "/report.md");
  EXPECT_NE(md.find("| end effectors | right_gripper, left_gripper |"), std::string::npos);
  EXPECT_NE(md.find("worst over the people and over the end effectors"), std::string::npos);
}

TEST(BatchCli, KilledAtRandomMomentsAndRestartedEndsWithExactlyTheRunsOfAnUninterruptedBatch) {
  TempDir dir("kill");
  // detour.yaml: every run solved, each 0.4-1.1 s (150 iterations after its first solution),
  // so that the batch outlasts the kills.
  const std::string batch = writeBatch(dir, "kill", 12, "", 150, detourPath());
  const std::string reference = dir / "reference";
  ASSERT_EQ(run("batch " + batch + " --out " + reference + " --quiet").status, 0);

  const std::string out = dir / "out";
  std::mt19937 rng(20261214);
  std::uniform_int_distribution<int> wait_ms(30, 700);
  int kills = 0;
  for (int attempt = 0; attempt < 40 && kills < 12; ++attempt) {
    const pid_t pid = spawnGroup({"batch", batch, "--out", out, "--workers", "2", "--quiet"});
    std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms(rng)));
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
          << "the batch ended before the kill with status " << status << " after " << kills << " kills";
      break;  // it finished before this kill
    }
    ::kill(-pid, SIGKILL);  // the batch and its workers
    ::waitpid(pid, &status, 0);
    ++kills;
  }
  EXPECT_GE(kills, 10) << "the batch finished too soon to be killed 10 times";
  const auto finish = run("batch " + batch + " --out " + out + " --quiet");
  ASSERT_EQ(finish.status, 0) << finish.err;
  const std::string db = out + "/results.db";
  EXPECT_EQ(*query(db, "PRAGMA integrity_check")[0][0], "ok");
  EXPECT_EQ(*query(db, "SELECT count(*), count(DISTINCT run) FROM safeplan_runs")[0][0], "24");
  EXPECT_EQ(*query(db, "SELECT count(*) FROM runs")[0][0], "24");
  EXPECT_EQ(*query(db, "SELECT count(*) FROM runs WHERE id NOT IN (SELECT run FROM safeplan_runs)")[0][0], "0");
  EXPECT_EQ(outcomes(out), outcomes(reference));
}

TEST(BatchCli, SameResultsWithAnyWorkersAndShardsAndInSafeplanPlan) {
  TempDir dir("determinism");
  // Sample 1 simulated and rendered (one frame a second, small); on detour.yaml, where every
  // run solves in 60 iterations (a plan to compare, frames to merge).
  const std::string batch =
      writeBatch(dir, "det", 3, "simulate: true\nframes: {runs: [1], fps: 1, size: 64x48}\n", 60, detourPath());
  ASSERT_EQ(run("batch " + batch + " --out " + dir / "w1" + " --workers 1 --quiet").status, 0);
  ASSERT_EQ(run("batch " + batch + " --out " + dir / "w2" + " --workers 2 --quiet").status, 0);
  ASSERT_EQ(run("batch " + batch + " --out " + dir / "s1" + " --shard 1/2 --quiet").status, 0);
  ASSERT_EQ(run("batch " + batch + " --out " + dir / "s2" + " --shard 2/2 --workers 2 --quiet").status, 0);
  const auto one = outcomes(dir / "w1");
  ASSERT_EQ(one.size(), 6u);
  EXPECT_EQ(outcomes(dir / "w2"), one);
  // Shard 1/2 holds runs 1, 3, 5; shard 2/2 runs 2, 4, 6.
  EXPECT_EQ(query(dir / "s1/results.db", "SELECT run FROM safeplan_runs ORDER BY run"),
            (Rows{{std::string("1")}, {std::string("3")}, {std::string("5")}}));
  const auto merged = run("batch merge " + dir / "s1" + " " + dir / "s2" + " --out " + dir / "merged");
  ASSERT_EQ(merged.status, 0) << merged.err;
  EXPECT_EQ(outcomes(dir / "merged"), one);
  EXPECT_EQ(*query(dir / "merged/results.db", "PRAGMA integrity_check")[0][0], "ok");
  EXPECT_TRUE(fs::exists(dir / "merged/results.log"));
  // The frames of shard 2's run 2 (sample 1) came along.
  EXPECT_TRUE(fs::exists(dir / "merged/frames/run-2-alpha2-k1/frame_00000.png"));

  // Run 4 (sample 2, alpha2) planned by `safeplan plan` on the scenario it used.
  const Rows row = query(dir / "w1/results.db", "SELECT scenario_yaml, plan FROM safeplan_runs WHERE run = 4");
  ASSERT_EQ(row.size(), 1u);
  ASSERT_TRUE(row[0][0]) << "run 4 keeps no scenario";
  ASSERT_TRUE(row[0][1]) << "run 4 has no plan";
  std::ofstream(dir / "run4.yaml") << *row[0][0];
  const auto plan = run("plan " + dir / "run4.yaml" + " --iterations 60 --threads 1 --alpha 0.3,0.7 --out " +
                        dir / "PLAN.json");
  ASSERT_EQ(plan.status, 0) << plan.err;
  const json mine = json::parse(slurp(dir / "PLAN.json"));
  const json batched = json::parse(*row[0][1]);
  EXPECT_EQ(mine.at("seed"), batched.at("seed"));
  EXPECT_EQ(mine.at("path"), batched.at("path"));
  EXPECT_EQ(mine.at("cost"), batched.at("cost"));
}

TEST(BatchCli, ShardsOfDifferentBatchesOrOverlappingShardsAreNotMerged) {
  TempDir dir("merge");
  const std::string a = writeBatch(dir, "a", 1), b = writeBatch(dir, "b", 1);
  ASSERT_EQ(run("batch " + a + " --out " + dir / "a" + " --quiet").status, 0);
  ASSERT_EQ(run("batch " + b + " --out " + dir / "b" + " --quiet").status, 0);
  ASSERT_EQ(run("batch " + a + " --out " + dir / "a2" + " --quiet").status, 0);
  expectBadInput("batch merge " + dir / "a" + " " + dir / "b" + " --out " + dir / "m", dir / "b/results.db",
                 "another batch file");
  expectBadInput("batch merge " + dir / "a" + " " + dir / "a2" + " --out " + dir / "m", dir / "a2/results.db",
                 "holds run 1");
  EXPECT_FALSE(fs::exists(dir / "m/results.db"));
}

TEST(BatchCli, AFolderOfAnotherBatchIsRefusedUnlessFresh) {
  TempDir dir("fresh");
  const std::string a = writeBatch(dir, "a", 1), b = writeBatch(dir, "b", 1);
  const std::string out = dir / "out";
  ASSERT_EQ(run("batch " + a + " --out " + out + " --quiet").status, 0);
  expectBadInput("batch " + b + " --out " + out, out + "/results.db", "another batch file");
  EXPECT_EQ(*query(out + "/results.db", "SELECT value FROM safeplan_batch WHERE key = 'name'")[0][0], "a");
  ASSERT_EQ(run("batch " + b + " --out " + out + " --fresh --quiet").status, 0);
  EXPECT_EQ(*query(out + "/results.db", "SELECT value FROM safeplan_batch WHERE key = 'name'")[0][0], "b");
  // Rerun on a complete folder: nothing to do, nothing added.
  ASSERT_EQ(run("batch " + b + " --out " + out + " --quiet").status, 0);
  EXPECT_EQ(*query(out + "/results.db", "SELECT count(*) FROM runs")[0][0], "2");
}

TEST(BatchCli, AWorkerThatCrashesFailsItsRunOnlyAndTheBatchGoesOn) {
  TempDir dir("crash");
  // Time budgets (1 s each): long enough to find the worker and kill it mid-run. On
  // detour.yaml, where run 2 solves within its second even under the sanitizers (balloons.yaml's
  // ring can take longer than that there).
  const std::string path = dir / "crash.yaml";
  std::ofstream(path) << "name: crash\nscenarios: [" << detourPath() << "]\nruns: 2\nbudget: {time: 1.0}\n"
                      << "threads: 1\nconfigurations:\n  - {name: alpha1}\n";
  const std::string out = dir / "out";
  const pid_t pid = spawnGroup({"batch", path, "--out", out, "--workers", "1"});
  std::vector<pid_t> workers;
  for (int i = 0; i < 100 && workers.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    workers = childrenOf(pid);
  }
  ASSERT_EQ(workers.size(), 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // An abort (SIGABRT) as a failed assertion or std::terminate would raise it; the
  // sanitizer builds turn SIGSEGV into an ordinary exit, SIGABRT they leave alone.
  ::kill(workers.front(), SIGABRT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);  // some run failed
  const Rows rows = query(out + "/results.db", "SELECT run, status, reason FROM safeplan_runs ORDER BY run");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(*rows[0][1], "failed");
  EXPECT_NE(rows[0][2]->find("signal 6"), std::string::npos) << *rows[0][2];
  EXPECT_EQ(*rows[1][1], "solved");
  EXPECT_EQ(*query(out + "/results.db", "SELECT status FROM runs WHERE id = 1")[0][0], "7");  // OMPL's "Crash"
}

TEST(BatchCli, ARunPastItsTimeoutIsKilledAndFails) {
  TempDir dir("timeout");
  const std::string path = dir / "t.yaml";
  std::ofstream(path) << "name: t\nscenarios: [" << balloonsPath() << "]\nruns: 1\nbudget: {time: 5.0}\n"
                      << "timeout: 0.5\nthreads: 1\nconfigurations:\n  - {name: alpha1}\n";
  const auto r = run("batch " + path + " --out " + dir / "out" + " --quiet");
  EXPECT_EQ(r.status, 1) << r.err;
  const Rows rows = query(dir / "out/results.db", "SELECT status, reason FROM safeplan_runs");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(*rows[0][0], "failed");
  EXPECT_NE(rows[0][1]->find("timed out"), std::string::npos) << *rows[0][1];
}

TEST(BatchCli, ReplayWritesTheRunsScenarioPlanAndSimulationAgain) {
  TempDir dir("replay");
  // detour.yaml: run 2 solves in 60 iterations, so it has a plan and a simulation to replay.
  const std::string batch = writeBatch(dir, "replay", 1, "simulate: true\n", 60, detourPath());
  ASSERT_EQ(run("batch " + batch + " --out " + dir / "out" + " --quiet").status, 0);
  const auto r = run("batch replay " + dir / "out" + " 2 --out " + dir / "run2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("the same outcome"), std::string::npos) << r.out;
  const Rows row =
      query(dir / "out/results.db", "SELECT scenario_yaml, plan, sim, status FROM safeplan_runs WHERE run = 2");
  ASSERT_EQ(row.size(), 1u);
  ASSERT_TRUE(row[0][0]) << "run 2 keeps no scenario";
  ASSERT_TRUE(row[0][1]) << "run 2 has no plan (status " << row[0][3].value_or("NULL") << ")";
  ASSERT_TRUE(row[0][2]) << "run 2 was not simulated (status " << row[0][3].value_or("NULL") << ")";
  EXPECT_EQ(slurp(dir / "run2/scenario.yaml"), *row[0][0]);
  EXPECT_EQ(json::parse(slurp(dir / "run2/PLAN.json")).at("path"), json::parse(*row[0][1]).at("path"));
  EXPECT_EQ(json::parse(slurp(dir / "run2/SIM.json")).at("summary"), json::parse(*row[0][2]));
  expectBadInput("batch replay " + dir / "out" + " 9 --out " + dir / "run9", "RUN", "expected a run from 1 to 2");
  expectBadInput("batch replay " + dir / "nowhere" + " 1 --out " + dir / "run1", "nowhere/results.db",
                 "no results database");
}

TEST(BatchCli, BadBatchFilesExitWith2NamingTheFileLineAndField) {
  TempDir dir("bad");
  const auto bad = [&](const std::string& extra, const std::string& field, const std::string& says) {
    const std::string path = writeBatch(dir, "bad", 1, extra);
    expectBadInput("batch " + path + " --out " + dir / "out", path + ":", says);
    expectBadInput("batch " + path + " --out " + dir / "out", field, says);
    EXPECT_FALSE(fs::exists(dir / "out/results.db"));
  };
  bad("colour: red\n", "colour", "unknown key");
  bad("simulate: 3\n", "simulate", "");
  bad("  - {human: nobody, heading: {uniform: [0, 1]}}\n", "vary[1].human", "no person named 'nobody'");
  bad("  - {obstacle: balloon_near, position: {uniform: [[0, 0, 0], [1, 1, 1]]}}\n", "position", "balloon on a rod");
  bad("frames: {runs: [4]}\nsimulate: true\n", "frames.runs[0]", "expected a sample number k from 1 to 1");
  bad("frames: {runs: [1]}\n", "frames", "frames need simulate: true");
  {
    const std::string path = dir / "budget.yaml";
    std::ofstream(path) << "name: p\nscenarios: [" << balloonsPath() << "]\nruns: 1\nbudget: {time: 1e300}\n";
    expectBadInput("batch " + path + " --out " + dir / "out", path + ":4: budget.time", "at most 1e+06 s");
  }
  {
    const std::string path = dir / "planner.yaml";
    std::ofstream(path) << "name: p\nscenarios: [" << balloonsPath() << "]\nruns: 1\nbudget: {iterations: 10}\n"
                        << "configurations:\n  - {name: x, planner: rrtsharp}\n";
    expectBadInput("batch " + path + " --out " + dir / "out", path + ":6: configurations[0].planner",
                   "unknown planner 'rrtsharp'");
  }
  for (const auto& [key, says] : {std::pair<std::string, std::string>{"shortening: simplify", "expected safe, none or ompl-simplify-max"},
                                  {"trajectory: smooth", "expected time-optimal or rest-to-rest"}}) {
    const std::string path = dir / "keys.yaml";
    std::ofstream(path) << "name: p\nscenarios: [" << balloonsPath() << "]\nruns: 1\nbudget: {iterations: 10}\n"
                        << "configurations:\n  - {name: x, " << key << "}\n";
    expectBadInput("batch " + path + " --out " + dir / "out", path + ":6: configurations[0]." + key.substr(0, key.find(':')),
                   says);
  }
  const std::string good = writeBatch(dir, "good", 1);
  expectBadInput("batch " + good + " --out " + dir / "out" + " --shard 3/2", "--shard", "1 <= I <= N");
  expectBadInput("batch " + dir / "missing.yaml" + " --out " + dir / "out", "missing.yaml", "cannot open");
  std::ofstream(dir / "a-file") << "not a folder\n";
  expectBadInput("batch " + good + " --out " + dir / "a-file", "a-file: --out", "is not a folder");
  EXPECT_EQ(slurp(dir / "a-file"), "not a folder\n");
}

}  // namespace
}  // namespace safeplan::test
