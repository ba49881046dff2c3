// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <chrono>
#include <cstddef>
#include <ctime>
#include <functional>
#include <limits>
#include <stop_token>

namespace lmp {

/// The calling thread's CPU time in seconds.
inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// The clocks a Budget reads, in seconds from any fixed origin. The default is the steady clock
/// and the planning thread's CPU clock; tests inject clocks they advance themselves, so that
/// time budgets are checked without depending on the machine's speed.
class PlanningClock {
 public:
  virtual ~PlanningClock() = default;
  [[nodiscard]] virtual double wall_seconds() const = 0;
  /// Must never advance faster than wall_seconds(), as a thread's CPU time cannot.
  [[nodiscard]] virtual double cpu_seconds() const = 0;
};

/// The steady clock and the calling thread's CPU clock.
class SystemClock final : public PlanningClock {
 public:
  [[nodiscard]] double wall_seconds() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  [[nodiscard]] double cpu_seconds() const override { return thread_cpu_seconds(); }
};

/// Where a running plan stands, for progress callbacks.
struct PlanningProgress {
  std::size_t iterations = 0;
  std::size_t tree_size = 0;
  double best_cost = std::numeric_limits<double>::infinity();  ///< infinite until the goal is reached
  double seconds = 0;                                          ///< wall time since solve() began
};

/// When a planner stops: whichever comes first of its limits and a stop request, checked before
/// every iteration.
struct Budget {
  std::size_t max_iterations = std::numeric_limits<std::size_t>::max();
  /// The run ends once the tree holds this many nodes (Sst: live nodes). An iteration adds at
  /// most one, so the tree ends with exactly this many unless another limit comes first. A tree
  /// may never get there (Sst's pruned tree levels off): pair it with another limit.
  std::size_t max_tree_size = std::numeric_limits<std::size_t>::max();
  double max_wall_seconds = std::numeric_limits<double>::infinity();
  double max_cpu_seconds = std::numeric_limits<double>::infinity();  ///< of the planning thread
  bool stop_at_first_solution = false;
  /// A stop requested from any thread (std::stop_source::request_stop) ends the run before its
  /// next iteration; the plan holds the best path found so far.
  std::stop_token stop{};
  /// Called on the planning thread every `progress_every` iterations and when the run ends
  /// (once per state: a run that ends on a multiple of `progress_every` reports it once).
  std::function<void(const PlanningProgress&)> on_progress{};
  std::size_t progress_every = 1000;
  const PlanningClock* clock = nullptr;  ///< nullptr: SystemClock
};

namespace detail {
/// Tracks one run against a Budget.
class BudgetTracker {
 public:
  explicit BudgetTracker(const Budget& budget)
      : budget_(budget), clock_(budget.clock ? budget.clock : &system_clock_),
        wall_start_(clock_->wall_seconds()), cpu_start_(clock_->cpu_seconds()), next_cpu_check_(budget.max_cpu_seconds) {}

  BudgetTracker(const BudgetTracker&) = delete;
  BudgetTracker& operator=(const BudgetTracker&) = delete;

  [[nodiscard]] double wall_seconds() const { return clock_->wall_seconds() - wall_start_; }

  /// Whether the run must stop before its next iteration. The CPU clock (a system call) is read
  /// only once the wall clock shows that the CPU budget could be spent: CPU time never runs
  /// ahead of wall time, so the check stays exact at a fraction of the cost.
  [[nodiscard]] bool exhausted(const PlanningProgress& now) {
    if (budget_.on_progress && now.iterations > 0 && budget_.progress_every > 0 &&
        now.iterations % budget_.progress_every == 0) {
      report(now);
    }
    const bool solved = now.best_cost < std::numeric_limits<double>::infinity();
    if (now.iterations >= budget_.max_iterations || now.tree_size >= budget_.max_tree_size) return true;
    if (solved && budget_.stop_at_first_solution) return true;
    if (budget_.stop.stop_requested()) return true;
    const bool wall_limited = budget_.max_wall_seconds < std::numeric_limits<double>::infinity();
    const bool cpu_limited = budget_.max_cpu_seconds < std::numeric_limits<double>::infinity();
    if (!wall_limited && !cpu_limited) return false;
    const double wall = wall_seconds();
    if (wall_limited && wall >= budget_.max_wall_seconds) return true;
    if (!cpu_limited || wall < next_cpu_check_) return false;
    const double cpu = clock_->cpu_seconds() - cpu_start_;
    if (cpu >= budget_.max_cpu_seconds) return true;
    next_cpu_check_ = wall + (budget_.max_cpu_seconds - cpu);
    return false;
  }

  /// The last progress report, when the run has ended (unless this state was just reported).
  void finish(const PlanningProgress& now) {
    if (budget_.on_progress && reported_ != now.iterations) report(now);
  }

 private:
  void report(PlanningProgress now) {
    reported_ = now.iterations;
    now.seconds = wall_seconds();
    budget_.on_progress(now);
  }

  const Budget& budget_;
  SystemClock system_clock_;
  const PlanningClock* clock_;
  double wall_start_;
  double cpu_start_;
  double next_cpu_check_;  ///< wall-clock seconds before which the CPU budget cannot end
  std::size_t reported_ = std::numeric_limits<std::size_t>::max();  ///< the iteration last reported
};
}  // namespace detail

}  // namespace lmp
