// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Termination: every limit alone and in combination, the same for all three planners.
#include <doctest/doctest.h>

#include <chrono>
#include <limits>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/planner/rrt.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/planner/sst.hpp>

#include "fixtures/disc_world.hpp"
#include "fixtures/wall_world.hpp"

namespace {
// Each planner on a problem it cannot solve (goal in the disc / behind a closed wall) or can.
struct RrtCase {
  static auto run(const lmp::Budget& budget, bool solvable) {
    lmp::Rrt<lmp::R2Space<double>, lmp::test::DiscModel, lmp::PathLength> p(lmp::test::disc_world_space(), {}, {},
                                                                           {.budget = budget});
    return p.solve({1, 1}, {solvable ? Eigen::Vector2d(9, 9) : Eigen::Vector2d(5, 5), 0.3}).stats;
  }
};
struct RrtStarCase {
  static auto run(const lmp::Budget& budget, bool solvable) {
    lmp::RrtStar<lmp::R2Space<double>, lmp::test::DiscModel, lmp::PathLength> p(lmp::test::disc_world_space(), {}, {},
                                                                               {.budget = budget});
    return p.solve({1, 1}, {solvable ? Eigen::Vector2d(9, 9) : Eigen::Vector2d(5, 5), 0.3}).stats;
  }
};
struct SstCase {
  static auto run(const lmp::Budget& budget, bool solvable) {
    lmp::Sst<lmp::UnicycleSystem, lmp::test::WallModel, lmp::EdgeCount> p(lmp::test::room_system(),
                                                                         {.opening = solvable ? 0.3 : 0.0}, {},
                                                                         {.budget = budget});
    return p.solve({1.0, 0.4, 1.5707963}, {{1.0, 1.6, 0}, 0.1}).stats;
  }
};
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
constexpr std::size_t many = std::numeric_limits<std::size_t>::max();
}  // namespace

TEST_CASE_TEMPLATE("budgets: iterations, wall time, CPU time, first solution, and the first of several to end",
                   Case, RrtCase, RrtStarCase, SstCase) {
  // Iterations alone: exactly that many.
  CHECK(Case::run({.max_iterations = 777}, false).iterations == 777);
  // Wall time alone: returns promptly, overrunning by no more than a few iterations' time.
  auto t0 = std::chrono::steady_clock::now();
  auto stats = Case::run({.max_iterations = many, .max_wall_seconds = 0.1}, false);
  double elapsed = seconds_since(t0);
  CHECK(stats.seconds >= 0.1);
  CHECK(elapsed < 0.5);
  CHECK(stats.seconds - 0.1 <= 0.05 + 5 * stats.seconds / double(stats.iterations));
  // CPU time alone, measured on this thread.
  const double cpu0 = lmp::detail::thread_cpu_seconds();
  stats = Case::run({.max_iterations = many, .max_cpu_seconds = 0.1}, false);
  const double cpu = lmp::detail::thread_cpu_seconds() - cpu0;
  CHECK(cpu >= 0.1);
  CHECK(cpu < 0.5);
  // The first of several limits ends the run: iterations before a long wall budget...
  t0 = std::chrono::steady_clock::now();
  CHECK(Case::run({.max_iterations = 50, .max_wall_seconds = 100, .max_cpu_seconds = 100}, false).iterations == 50);
  CHECK(seconds_since(t0) < 0.5);
  // ... and a short wall budget before many iterations.
  stats = Case::run({.max_iterations = 100'000'000, .max_wall_seconds = 0.05, .max_cpu_seconds = 100}, false);
  CHECK(stats.iterations < 100'000'000);
  CHECK(stats.seconds < 0.5);
  // First solution: stops as soon as the goal is reached, sooner than the full budget.
  const auto first = Case::run({.max_iterations = 200'000, .stop_at_first_solution = true}, true);
  CHECK(first.iterations < 200'000);
  CHECK(first.first_solution_seconds <= first.seconds);
  CHECK(first.first_solution_seconds > 0);
}
