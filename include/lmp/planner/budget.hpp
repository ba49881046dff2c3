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
      : budget_(budget), wall_start_(std::chrono::steady_clock::now()), cpu_start_(thread_cpu_seconds()) {}

  [[nodiscard]] double wall_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  }
  [[nodiscard]] bool exhausted(std::size_t iterations, bool solved) const {
    if (iterations >= budget_.max_iterations || (solved && budget_.stop_at_first_solution)) return true;
    if (budget_.max_wall_seconds < std::numeric_limits<double>::infinity() && wall_seconds() >= budget_.max_wall_seconds) {
      return true;
    }
    return budget_.max_cpu_seconds < std::numeric_limits<double>::infinity() &&
           thread_cpu_seconds() - cpu_start_ >= budget_.max_cpu_seconds;
  }

 private:
  Budget budget_;
  std::chrono::steady_clock::time_point wall_start_;
  double cpu_start_;
};
}  // namespace detail

}  // namespace lmp
