// bench_startup: how long a `safeplan` process takes, start to exit (issue 11: a `safeplan
// plan` on balloons starts planning within 30 ms of being started). Each iteration spawns
// the built tool (posix_spawn, output to /dev/null) and waits for it; the time is the wall
// time from the spawn to the end of the wait (manual time).
//
//  - BM_ProcessPlanBalloons: `safeplan plan scenarios/balloons.yaml --iterations 1
//    --threads 1 --out TMP`: loading the libraries, reading the scenario (URDF, sphere
//    covers, the exact start and goal checks), one planner iteration, writing PLAN.json and
//    exiting. One iteration of BiRRTStar is about 1 ms, so this is the time to the start of
//    planning plus a few milliseconds.
//  - BM_ProcessHelp: `safeplan --help`: the process alone (libraries, static
//    initialisers, the command line), no scenario.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace {

// Runs the program with its arguments, stdout and stderr to /dev/null; the exit status, or
// -1 when it could not be started or did not exit normally.
int run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void timeProcess(benchmark::State& state, const std::vector<std::string>& args) {
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const int status = run(args);
    const auto end = std::chrono::steady_clock::now();
    if (status != 0) {
      state.SkipWithError(("'" + args[0] + "' exited with status " + std::to_string(status)).c_str());
      return;
    }
    state.SetIterationTime(std::chrono::duration<double>(end - start).count());
  }
}

void BM_ProcessPlanBalloons(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("bench_startup." + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  timeProcess(state, {SAFEPLAN_CLI, "plan", SAFEPLAN_SOURCE_DIR "/scenarios/balloons.yaml", "--iterations", "1",
                      "--threads", "1", "--out", (dir / "PLAN.json").string()});
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ProcessPlanBalloons)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_ProcessHelp(benchmark::State& state) { timeProcess(state, {SAFEPLAN_CLI, "--help"}); }
BENCHMARK(BM_ProcessHelp)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
