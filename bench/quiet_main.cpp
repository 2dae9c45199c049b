// The main() of the benchmark programs that plan (bench_planner, bench_checking): Google
// Benchmark's, with OMPL's progress messages (and its note that the generator is seeded only
// once per process) silenced, since they would bury the figures.
#include <benchmark/benchmark.h>

#include <ompl/util/Console.h>

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
