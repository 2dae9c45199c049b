// Outputs under hostile conditions (issue 13, items 13, 14, 15 and 17): an output that is not
// a regular file, standard output, an output that cannot be written found before the work,
// a disk that fills midway (a file-size limit stands in for it), SIGINT/SIGTERM and SIGKILL
// during the video's encoding, and what libpng and ffmpeg say on failure. Each failure: exit
// status 2 (128 + the signal for one), one line on stderr, nothing partial left behind.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"
#include "input_support.hpp"
#include "test_support.hpp"

namespace safeplan {
namespace {

namespace fs = std::filesystem;
using test::run;
using test::RunResult;
using test::slurp;
using test::TempDir;

const std::string kDetour = test::sourcePath("scenarios/detour.yaml");  // solves in a few ms

int lineCount(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

// The entries of `dir` (names, hidden ones too), sorted.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A plan of the detour scenario in `dir`/P.json.
std::string detourPlan(const TempDir& dir) {
  const std::string plan = (dir.path() / "P.json").string();
  const RunResult r = run("plan " + kDetour + " --time 0.5 --threads 1 --seed 1 --out " + plan);
  EXPECT_EQ(r.status, 0) << r.err;
  return plan;
}

// The tool started in the background through /bin/sh (`exec`, so the pid is the tool's),
// optionally with a file-size limit (the disk that fills: writes past it fail with EFBIG;
// SIGXFSZ is ignored, as it would not be raised by a full disk) and a PATH in front.
struct Started {
  pid_t pid = -1;
  fs::path out, err;
};
Started start(const TempDir& dir, const std::string& args, std::optional<rlim_t> max_file_bytes = std::nullopt,
              const std::string& path_first = "") {
  Started s;
  s.out = dir.path() / "stdout";
  s.err = dir.path() / "stderr";
  const std::string command = "exec " + std::string(SAFEPLAN_CLI) + " " + args + " >" + s.out.string() + " 2>" + s.err.string();
  std::string path_env = std::string("PATH=") + (path_first.empty() ? "" : path_first + ":") + std::getenv("PATH");
  s.pid = ::fork();
  if (s.pid == 0) {
    if (max_file_bytes) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{*max_file_bytes, *max_file_bytes};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    ::putenv(path_env.data());
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return s;
}

// Its exit status (128 + the signal when a signal ended it) and its output.
RunResult finish(const Started& s) {
  int status = 0;
  ::waitpid(s.pid, &status, 0);
  RunResult r;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(s.out);
  r.err = slurp(s.err);
  return r;
}

// A stand-in for ffmpeg that says where it runs and then waits (so that the test can signal
// the tool while it "encodes"), or fails saying why.
std::string fakeFfmpeg(const TempDir& dir, const std::string& body) {
  const std::string bin = (dir.path() / "bin").string();
  const std::string path = dir.write("bin/ffmpeg", "#!/bin/sh\n" + body);
  ::chmod(path.c_str(), 0755);
  return bin;
}

// Whether process `pid` is gone (or a zombie, which no longer runs), waiting up to 10 s.
bool goneWithin10s(pid_t pid) {
  for (int i = 0; i < 200; ++i) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    if (!stat) return true;
    std::string line;
    std::getline(stat, line);
    const std::size_t close = line.rfind(')');
    if (close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z') return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// The pid the fake ffmpeg wrote, waiting up to 60 s for it.
pid_t waitForPid(const fs::path& file) {
  for (int i = 0; i < 1200; ++i) {
    const std::string text = slurp(file);
    if (!text.empty() && text.back() == '\n') return static_cast<pid_t>(std::stol(text));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return -1;
}

// Item 13: a device, a FIFO, a folder or a symbolic link at --out stays as it is, and the
// refusal comes before any work: the error names the output, not the missing scenario.
TEST(Outputs, OnlyARegularFileIsEverReplacedAndTheCheckComesFirst) {
  TempDir dir;
  const fs::path fifo = dir.path() / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const fs::path link = dir.path() / "link.json";
  dir.write("target.json", "{}\n");
  fs::create_symlink(dir.path() / "target.json", link);
  const std::string missing = (dir.path() / "missing.yaml").string();
  for (const fs::path& out : {fifo, link, dir.path()}) {
    for (const std::string& command :
         {"plan " + missing + " --out ", "simulate " + missing + " --plan P.json --out ", "render " + missing + " --out ",
          "awareness-grid " + missing + " --out ", "import " + missing + " --robot r.urdf --out "}) {
      const RunResult r = run(command + out.string());
      EXPECT_EQ(r.status, 2) << command << out << "\n" << r.err;
      EXPECT_EQ(lineCount(r.err), 1) << r.err;
      EXPECT_NE(r.err.find("not a regular file; not replaced"), std::string::npos) << command << out << "\n" << r.err;
      EXPECT_EQ(r.err.find("missing.yaml"), std::string::npos) << "the work began before the output was checked: " << r.err;
    }
  }
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo)));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(slurp(dir.path() / "target.json"), "{}\n");
  // The device itself, where the test may open it: /dev/null is never replaced.
  const RunResult r = run("plan " + missing + " --out /dev/null");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  // A folder that does not exist is found before the work too.
  const RunResult nowhere = run("plan " + missing + " --out " + (dir.path() / "no" / "P.json").string());
  EXPECT_EQ(nowhere.status, 2);
  EXPECT_NE(nowhere.err.find("its folder does not exist"), std::string::npos) << nowhere.err;
}

// Item 13: "-" writes a text output on standard output, which then holds only it (the
// summary goes to standard error); a binary output refuses it.
TEST(Outputs, ADashWritesTheTextOutputsOnStandardOutput) {
  TempDir dir;
  const RunResult plan = run("plan " + kDetour + " --time 0.5 --threads 1 --out -");
  ASSERT_EQ(plan.status, 0) << plan.err;
  const nlohmann::json j = nlohmann::json::parse(plan.out);
  EXPECT_TRUE(j.contains("path"));
  EXPECT_NE(plan.err.find("wrote standard output"), std::string::npos) << plan.err;
  EXPECT_FALSE(fs::exists("-"));

  const std::string plan_file = dir.write("P.json", plan.out);
  const RunResult sim = run("simulate " + kDetour + " --plan " + plan_file + " --out -");
  ASSERT_EQ(sim.status, 0) << sim.err;
  EXPECT_TRUE(nlohmann::json::parse(sim.out).contains("summary"));
  EXPECT_TRUE(nlohmann::json::parse(sim.err).contains("goal_error"));

  const RunResult grid = run("awareness-grid " + kDetour + " --resolution 0.5 --out -");
  ASSERT_EQ(grid.status, 0) << grid.err;
  EXPECT_EQ(grid.out.rfind("x,y,z,", 0), 0u) << grid.out.substr(0, 80);
  EXPECT_GT(lineCount(grid.out), 2);

  const RunResult png = run("render " + kDetour + " --out -");
  EXPECT_EQ(png.status, 2);
  EXPECT_TRUE(png.out.empty());
  EXPECT_NE(png.err.find("--out: expected a file name"), std::string::npos) << png.err;
}

// Item 14: an unwritable --out is found before the simulation and its frames; a disk that
// fills midway (here: a 4 kB file-size limit, which the frames pass and SIM.json does not)
// leaves no frame, no video and no temporary in the frames folder.
TEST(Outputs, FramesReachTheirFolderOnlyWithACompleteRun) {
  TempDir dir;
  const std::string plan = detourPlan(dir);
  const fs::path frames = dir.path() / "frames";
  const RunResult early = run("simulate " + kDetour + " --plan " + plan + " --out " + (dir.path() / "no" / "S.json").string() +
                              " --frames " + frames.string() + " --fps 5 --size 32x24");
  EXPECT_EQ(early.status, 2) << early.err;
  EXPECT_FALSE(fs::exists(frames)) << "frames made before the output was checked";

  // ffmpeg, when there, would meet the limit first: a stand-in writes a small video.
  const std::string bin = fakeFfmpeg(dir, "for a; do last=$a; done\nprintf mp4 > \"$last\"\n");
  const RunResult full = finish(start(dir, "simulate " + kDetour + " --plan " + plan + " --out " +
                                                (dir.path() / "S.json").string() + " --frames " + frames.string() +
                                                " --fps 5 --size 32x24",
                                            4096, bin));
  EXPECT_EQ(full.status, 2) << full.err;
  EXPECT_EQ(lineCount(full.err), 1) << full.err;
  EXPECT_NE(full.err.find("S.json: --out: writing the output file failed: File too large"), std::string::npos) << full.err;
  EXPECT_EQ(entries(frames), std::vector<std::string>{}) << "frames left by a failed run";
  EXPECT_FALSE(fs::exists(dir.path() / "S.json"));

  // Without the limit the same run puts its frames in place.
  const RunResult ok = run("simulate " + kDetour + " --plan " + plan + " --out " + (dir.path() / "S.json").string() +
                           " --frames " + frames.string() + " --fps 5 --size 32x24");
  ASSERT_EQ(ok.status, 0) << ok.err;
  const auto names = entries(frames);
  EXPECT_GT(std::count_if(names.begin(), names.end(), [](const std::string& n) { return n.rfind("frame_", 0) == 0; }), 3);
  EXPECT_TRUE(std::none_of(names.begin(), names.end(), [](const std::string& n) { return n[0] == '.'; }));
}

// Item 17: libpng's own "libpng error: Write Error" line is not printed: its words are in the
// tool's one line, with the system's reason.
TEST(Outputs, AFullDiskIsOneLineWithLibpngsWordsInIt) {
  TempDir dir;
  const fs::path png = dir.path() / "frame.png";
  const RunResult r = finish(start(dir, "render " + kDetour + " --size 320x240 --out " + png.string(), 1024));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("frame.png: --out: writing the PNG image failed: libpng: Write Error (File too large)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"stderr", "stdout"}));
}

// Item 17: ffmpeg's messages go to a log; a failure quotes its last line in the one line.
TEST(Outputs, AFailingFfmpegIsOneLineQuotingIt) {
  TempDir dir;
  const std::string plan = detourPlan(dir);
  const std::string bin = fakeFfmpeg(dir, "echo 'some progress' >&2\necho 'Unknown encoder libx264' >&2\nexit 1\n");
  const fs::path frames = dir.path() / "frames";
  const RunResult r = finish(start(dir,
                                   "simulate " + kDetour + " --plan " + plan + " --out " + (dir.path() / "S.json").string() +
                                       " --frames " + frames.string() + " --fps 5 --size 32x24",
                                   std::nullopt, bin));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("ffmpeg failed to encode the frames (status 1): Unknown encoder libx264"), std::string::npos) << r.err;
  EXPECT_EQ(entries(frames), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(dir.path() / "S.json"));
}

// Item 15: SIGINT or SIGTERM while ffmpeg encodes: ffmpeg is stopped, the frames' temporary
// folder removed, one line, status 128 + the signal; nothing written.
TEST(Outputs, SigintAndSigtermStopTheChildAndRemoveTheTemporaries) {
  for (const int sig : {SIGINT, SIGTERM}) {
    TempDir dir;
    const std::string plan = detourPlan(dir);
    const fs::path pid_file = dir.path() / "ffmpeg.pid";
    const std::string bin = fakeFfmpeg(dir, "echo $$ > " + pid_file.string() + ".part\nmv " + pid_file.string() +
                                                ".part " + pid_file.string() + "\nexec sleep 60\n");
    const fs::path frames = dir.path() / "frames";
    const Started s = start(dir,
                            "simulate " + kDetour + " --plan " + plan + " --out " + (dir.path() / "S.json").string() +
                                " --frames " + frames.string() + " --fps 5 --size 32x24",
                            std::nullopt, bin);
    const pid_t ffmpeg = waitForPid(pid_file);
    ASSERT_GT(ffmpeg, 0) << "the fake ffmpeg never ran";
    EXPECT_EQ(entries(frames).size(), 1u) << "the temporary folder, and only it";
    ::kill(s.pid, sig);
    const RunResult r = finish(s);
    EXPECT_EQ(r.status, 128 + sig) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"), std::string::npos) << r.err;
    EXPECT_TRUE(goneWithin10s(ffmpeg)) << "ffmpeg outlived the tool";
    EXPECT_EQ(entries(frames), std::vector<std::string>{});
    EXPECT_FALSE(fs::exists(dir.path() / "S.json"));
  }
}

// A batch's results folder in `dir`/results whose run 2 can be replayed: two configurations
// of the detour scenario, 60 iterations; run 2 solves (as in
// BatchCli.ReplayWritesTheRunsScenarioPlanAndSimulationAgain), so it has a simulation; its
// frames small and few.
fs::path replayableResults(const TempDir& dir) {
  const std::string batch = dir.write("r.yaml", "name: r\nscenarios: [" + kDetour +
                                                    "]\nruns: 1\nseed: 5\nbudget: {iterations: 60}\nthreads: 1\n"
                                                    "simulate: true\nframes: {runs: [], fps: 5, size: 32x24}\n"
                                                    "configurations:\n"
                                                    "  - {name: alpha1, planner: birrtstar, alpha: [0.7, 0.3]}\n"
                                                    "  - {name: alpha2, planner: birrtstar, alpha: [0.3, 0.7]}\n");
  const fs::path results = dir.path() / "results";
  const RunResult b = run("batch " + batch + " --out " + results.string() + " --quiet");
  EXPECT_EQ(b.status, 0) << b.err;
  return results;
}

// Item 14 for `batch replay`: its outputs are checked before the run is planned and
// simulated, and its frames reach their folder only with the rest (before, a replay whose
// SIM.json failed left its frames in place).
TEST(Outputs, BatchReplayChecksItsOutputsFirstAndPlacesItsFramesLast) {
  TempDir dir;
  const fs::path results = replayableResults(dir);
  const fs::path replayed = dir.path() / "run2";
  fs::create_directories(replayed / "SIM.json");
  const RunResult r = run("batch replay " + results.string() + " 2 --out " + replayed.string() + " --frames");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find((replayed / "SIM.json").string() + ": --out: exists and is not a regular file"), std::string::npos)
      << r.err;
  EXPECT_EQ(entries(replayed), std::vector<std::string>{"SIM.json"}) << "written before the check";
  fs::remove(replayed / "SIM.json");

  // A file-size limit of 200 kB: scenario.yaml (1.4 kB), PLAN.json (93 kB) and each frame
  // (under 1 kB) fit, SIM.json (1.2 MB) does not. A stand-in ffmpeg writes a small video.
  const std::string bin = fakeFfmpeg(dir, "for a; do last=$a; done\nprintf mp4 > \"$last\"\n");
  const RunResult full =
      finish(start(dir, "batch replay " + results.string() + " 2 --out " + replayed.string() + " --frames", 200000, bin));
  EXPECT_EQ(full.status, 2) << full.err;
  EXPECT_EQ(lineCount(full.err), 1) << full.err;
  EXPECT_NE(full.err.find("SIM.json: --out: writing the output file failed: File too large"), std::string::npos)
      << full.err;
  EXPECT_EQ(entries(replayed / "frames"), std::vector<std::string>{}) << "frames left by a failed replay";
  EXPECT_FALSE(fs::exists(replayed / "SIM.json"));
}

// Item 15 for `batch replay`, which starts no workers (the batch runner's own SIGINT handling
// is not there): SIGINT while ffmpeg encodes the replayed run's frames stops ffmpeg and
// removes the frames' temporary folder. Before, the default action ended the tool silently
// and left the folder.
TEST(Outputs, SigintDuringABatchReplayRemovesItsTemporaries) {
  TempDir dir;
  const fs::path results = replayableResults(dir);
  const fs::path pid_file = dir.path() / "ffmpeg.pid";
  const std::string bin = fakeFfmpeg(dir, "echo $$ > " + pid_file.string() + ".part\nmv " + pid_file.string() +
                                              ".part " + pid_file.string() + "\nexec sleep 60\n");
  const fs::path replayed = dir.path() / "run2";
  const Started s = start(dir, "batch replay " + results.string() + " 2 --out " + replayed.string() + " --frames",
                          std::nullopt, bin);
  const pid_t ffmpeg = waitForPid(pid_file);
  ASSERT_GT(ffmpeg, 0) << "the fake ffmpeg never ran";
  EXPECT_EQ(entries(replayed / "frames").size(), 1u) << "the temporary folder, and only it";
  ::kill(s.pid, SIGINT);
  const RunResult r = finish(s);
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("interrupted by SIGINT: stopped; 1 unfinished output removed"), std::string::npos) << r.err;
  EXPECT_TRUE(goneWithin10s(ffmpeg)) << "ffmpeg outlived the tool";
  EXPECT_EQ(entries(replayed / "frames"), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(replayed / "SIM.json"));
}

// Item 15: SIGKILL while ffmpeg encodes: ffmpeg dies with the tool (PR_SET_PDEATHSIG), and
// the next run into the same folder removes the dead run's temporary folder.
TEST(Outputs, FfmpegDiesWithAKilledToolAndTheNextRunRemovesItsLeftovers) {
  TempDir dir;
  const std::string plan = detourPlan(dir);
  const fs::path pid_file = dir.path() / "ffmpeg.pid";
  const std::string bin = fakeFfmpeg(dir, "echo $$ > " + pid_file.string() + ".part\nmv " + pid_file.string() + ".part " +
                                              pid_file.string() + "\nexec sleep 60\n");
  const fs::path frames = dir.path() / "frames";
  const std::string args = "simulate " + kDetour + " --plan " + plan + " --out " + (dir.path() / "S.json").string() +
                           " --frames " + frames.string() + " --fps 5 --size 32x24";
  const Started s = start(dir, args, std::nullopt, bin);
  const pid_t ffmpeg = waitForPid(pid_file);
  ASSERT_GT(ffmpeg, 0) << "the fake ffmpeg never ran";
  ::kill(s.pid, SIGKILL);
  EXPECT_EQ(finish(s).status, 128 + SIGKILL);
  EXPECT_TRUE(goneWithin10s(ffmpeg)) << "ffmpeg outlived the killed tool";
  const auto left = entries(frames);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].rfind(".safeplan.tmp", 0), 0u) << left[0];

  const RunResult again = run(args);  // the real ffmpeg, if any
  ASSERT_EQ(again.status, 0) << again.err;
  const auto names = entries(frames);
  EXPECT_TRUE(std::none_of(names.begin(), names.end(), [](const std::string& n) { return n[0] == '.'; }))
      << "the killed run's temporary folder is still there";
}

}  // namespace
}  // namespace safeplan
