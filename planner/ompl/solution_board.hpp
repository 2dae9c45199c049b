#pragma once
// What the planner instances of one BiRRTStar::solve() share (§5.1.6, C-Forest): the best
// solution over all instances, the statistics timeline and each instance's counters. Every
// instance offers its improvements here; with C-Forest on, instances also read the best
// solution back and take its states into their own trees.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

#include "safeplan/ompl/birrt_star.hpp"

namespace safeplan::omplx {

/// Counters of one instance: written by its thread only, read by anyone (relaxed atomics).
struct InstanceCounters : CounterSet<std::atomic<std::uint64_t>> {
  /// Only the owning thread writes: a relaxed load and store, no read-modify-write.
  static void add(std::atomic<std::uint64_t>& c, std::int64_t n = 1) {
    c.store(c.load(std::memory_order_relaxed) + static_cast<std::uint64_t>(n), std::memory_order_relaxed);
  }
};

class SolutionBoard {
 public:
  SolutionBoard(std::size_t instances, const CostWeights& weights, const BiRRTStarSettings& settings);

  double elapsed() const;  ///< [s] since construction

  /// Offers a solution found by an instance: it becomes the best when there is none yet or
  /// when it is preferred (>_g) over the best. Returns whether it was taken. The sequence of
  /// best solutions therefore never gets worse by >_g, whatever the instances do.
  bool offer(BiRRTStarSolution solution);
  std::optional<BiRRTStarSolution> best() const;
  /// Changes each time offer() takes a solution (cheap to poll).
  std::uint64_t version() const { return version_.load(std::memory_order_acquire); }

  /// A statistics sample now (the monitor calls this every timeline_period).
  void sample();
  std::vector<ProgressSample> timeline() const;
  BiRRTStarCounters totals() const;
  double firstSolutionTime() const;

  InstanceCounters& counters(std::size_t instance) { return counters_[instance]; }

  /// Iteration budget over all instances: true while this instance may run one more.
  bool takeIteration();
  /// Set when the cost target is met, the budget is spent, or the caller asks to stop.
  bool stopRequested() const { return stop_.load(std::memory_order_acquire); }
  void requestStop() { stop_.store(true, std::memory_order_release); }

 private:
  void sampleLocked(bool improvement);  // mutex_ held
  CostWeights weights_;
  BiRRTStarSettings settings_;
  std::chrono::steady_clock::time_point start_;
  std::vector<InstanceCounters> counters_;
  std::atomic<std::uint64_t> version_{0};
  std::atomic<std::uint64_t> iterations_{0};
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::optional<BiRRTStarSolution> best_;
  std::optional<Cost> reference_;
  double first_solution_time_ = -1.0;
  std::vector<ProgressSample> timeline_;
};

}  // namespace safeplan::omplx
