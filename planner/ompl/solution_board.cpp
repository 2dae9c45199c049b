#include "solution_board.hpp"

#include <utility>

namespace safeplan::omplx {

SolutionBoard::SolutionBoard(std::size_t instances, const CostWeights& weights, const BiRRTStarSettings& settings)
    : weights_(weights), settings_(settings), start_(std::chrono::steady_clock::now()), counters_(instances),
      reference_(settings.reference) {}

double SolutionBoard::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool SolutionBoard::offer(BiRRTStarSolution solution) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (best_ && !preferred(solution.cost, best_->cost, weights_)) return false;
  if (!best_) first_solution_time_ = solution.time;
  if (!reference_) reference_ = solution.cost;
  best_ = std::move(solution);
  version_.fetch_add(1, std::memory_order_acq_rel);
  const bool clearance_met = !settings_.target_clearance || best_->cost.clearance.layer1 >= *settings_.target_clearance;
  const bool awareness_met = !settings_.target_awareness || best_->cost.awareness.layer1 <= *settings_.target_awareness;
  if ((settings_.target_clearance || settings_.target_awareness) && clearance_met && awareness_met) requestStop();
  sampleLocked(true);
  return true;
}

std::optional<BiRRTStarSolution> SolutionBoard::best() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return best_;
}

void SolutionBoard::sample() {
  const std::lock_guard<std::mutex> lock(mutex_);
  sampleLocked(false);
}

void SolutionBoard::sampleLocked(bool improvement) {
  ProgressSample s;
  s.time = elapsed();
  s.improvement = improvement;
  s.solved = best_.has_value();
  if (best_) {
    s.best = best_->cost;
    s.g_score = g(best_->cost, *reference_, weights_);
  }
  s.counters = totals();
  timeline_.push_back(s);
}

std::vector<ProgressSample> SolutionBoard::timeline() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return timeline_;
}

double SolutionBoard::firstSolutionTime() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return first_solution_time_;
}

BiRRTStarCounters SolutionBoard::totals() const {
  BiRRTStarCounters t;
  for (const InstanceCounters& c : counters_) {
    forEachCounter([](const char*, std::uint64_t& total, const std::atomic<std::uint64_t>& v) {
      total += v.load(std::memory_order_relaxed);
    }, t, c);
  }
  return t;
}

bool SolutionBoard::takeIteration() {
  if (settings_.max_iterations == 0) return true;
  if (iterations_.fetch_add(1, std::memory_order_relaxed) < settings_.max_iterations) return true;
  requestStop();
  return false;
}

}  // namespace safeplan::omplx
