// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <chrono>
#include <cstddef>
#include <ctime>
#include <limits>

namespace lmp {

/// When a planner stops: whichever limit comes first, checked every iteration.
struct Budget {
  std::size_t max_iterations = std::numeric_limits<std::size_t>::max();
  double max_wall_seconds = std::numeric_limits<double>::infinity();
  double max_cpu_seconds = std::numeric_limits<double>::infinity();  ///< of the planning thread
  bool stop_at_first_solution = false;
};

namespace detail {
/// The calling thread's CPU time in seconds.
inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// Tracks one run against a Budget.
class BudgetClock {
 public:
  explicit BudgetClock(const Budget& budget)
      : budget_(budget), wall_start_(std::chrono::steady_clock::now()), cpu_start_(thread_cpu_seconds()) {
    next_cpu_check_ = budget.max_cpu_seconds;
  }

  [[nodiscard]] double wall_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  }
  /// Whether the run must stop. The CPU clock (a system call) is read only once the wall clock
  /// shows that the CPU budget could be spent: a thread's CPU time never runs ahead of the
  /// wall-clock time, so the check stays exact at a fraction of the cost.
  [[nodiscard]] bool exhausted(std::size_t iterations, bool solved) {
    if (iterations >= budget_.max_iterations || (solved && budget_.stop_at_first_solution)) return true;
    const bool wall_limited = budget_.max_wall_seconds < std::numeric_limits<double>::infinity();
    const bool cpu_limited = budget_.max_cpu_seconds < std::numeric_limits<double>::infinity();
    if (!wall_limited && !cpu_limited) return false;
    const double wall = wall_seconds();
    if (wall_limited && wall >= budget_.max_wall_seconds) return true;
    if (!cpu_limited || wall < next_cpu_check_) return false;
    const double cpu = thread_cpu_seconds() - cpu_start_;
    if (cpu >= budget_.max_cpu_seconds) return true;
    next_cpu_check_ = wall + (budget_.max_cpu_seconds - cpu);
    return false;
  }

 private:
  Budget budget_;
  std::chrono::steady_clock::time_point wall_start_;
  double cpu_start_;
  double next_cpu_check_ = 0;  ///< wall-clock seconds before which the CPU budget cannot end
};
}  // namespace detail

}  // namespace lmp
