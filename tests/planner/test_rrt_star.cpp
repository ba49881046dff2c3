// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/planner/rrt_star.hpp>

#include "fixtures/disc_world.hpp"

namespace {
using State = Eigen::Vector2d;
using Planner = lmp::RrtStar<lmp::R2Space<double>, lmp::test::DiscModel, lmp::PathLength>;

// The exact shortest path from (1, 1) to the goal ball around (9, 9) past the disc of radius 2
// at (5, 5): a tangent, an arc, a tangent, minus the goal tolerance.
double shortest_length(double tolerance) {
  const double centre_distance = std::sqrt(32.0), r = 2;
  const double tangent = std::sqrt(centre_distance * centre_distance - r * r);
  const double arc = r * (std::numbers::pi - 2 * std::acos(r / centre_distance));
  return 2 * tangent + arc - tolerance;
}
}  // namespace

TEST_CASE("rrt*: converges to within 2% of the exact shortest path, never below it") {
  const double tolerance = 0.05;
  const double optimum = shortest_length(tolerance);
  Planner planner(lmp::test::disc_world_space(), {}, {}, {.range = 1.0, .seed = 3, .budget = {.max_iterations = 20'000}});
  const auto plan = planner.solve({1, 1}, {{9, 9}, tolerance});
  REQUIRE(plan.solved);
  MESSAGE("rrt* path length " << plan.cost << ", optimum " << optimum);
  CHECK(plan.cost >= optimum - 1e-9);
  CHECK(plan.cost <= 1.02 * optimum);
  // The plan is consistent: its edges avoid the disc and their costs add up.
  double length = 0;
  for (std::size_t i = 0; i + 1 < plan.states.size(); ++i) {
    const State &a = plan.states[i], &b = plan.states[i + 1];
    CHECK(lmp::test::DiscModel{}.clearance(a, b) > 2.0);
    CHECK((b - a).norm() <= 1.0 + 1e-12);
    length += (b - a).norm();
  }
  CHECK(plan.cost == doctest::Approx(length));
  // Anytime: the best cost never increases.
  const auto& trace = plan.stats.cost_trace;
  REQUIRE(!trace.empty());
  for (std::size_t i = 1; i < trace.size(); ++i) CHECK(trace[i].cost < trace[i - 1].cost);
  CHECK(trace.back().cost == doctest::Approx(plan.cost));
}

TEST_CASE("rrt*: more iterations never give a worse plan; the same seed the same plan") {
  double previous = std::numeric_limits<double>::infinity();
  for (const std::size_t n : {2'000u, 8'000u, 32'000u}) {
    CAPTURE(n);
    Planner planner(lmp::test::disc_world_space(), {}, {}, {.range = 1.0, .seed = 5, .budget = {.max_iterations = n}});
    const double cost = planner.solve({1, 1}, {{9, 9}, 0.05}).cost;
    CHECK(cost <= previous);
    previous = cost;
  }
  Planner a(lmp::test::disc_world_space(), {}, {}, {.seed = 7, .budget = {.max_iterations = 3'000}});
  Planner b(lmp::test::disc_world_space(), {}, {}, {.seed = 7, .budget = {.max_iterations = 3'000}});
  CHECK(a.solve({1, 1}, {{9, 9}, 0.3}).states == b.solve({1, 1}, {{9, 9}, 0.3}).states);
}

namespace {
// The disc world with a shortest motion, as the rover's model has (0.15 m): nearer targets are
// outside what it estimates.
struct ShortestMotionDiscModel : lmp::test::DiscModel {
  static constexpr double shortest = 0.15;
  [[nodiscard]] bool in_range(const State& a, const State& b) const { return (b - a).norm() >= shortest; }
};
using ShortestMotionPlanner = lmp::RrtStar<lmp::R2Space<double>, ShortestMotionDiscModel, lmp::PathLength>;
}  // namespace

TEST_CASE("rrt*: with a shortest motion, the tree stops growing once the radius falls below it, unless min_radius holds it up") {
  // gamma 2 in the plane: r(n) = 2 sqrt(log(n + 1) / (n + 1)) falls below 0.15 m at n = 1,270.
  const auto crossing = [] {
    double n = 1;
    while (2 * std::sqrt(std::log(n + 1) / (n + 1)) >= ShortestMotionDiscModel::shortest) ++n;
    return n;
  }();
  CHECK(crossing == 1270);
  const double tolerance = 0.05, optimum = shortest_length(tolerance);
  const auto solve = [&](double min_radius, std::size_t iterations) {
    ShortestMotionPlanner planner(lmp::test::disc_world_space(), {}, {},
                                  {.range = 1.0, .gamma = 2, .min_radius = min_radius, .seed = 3, .budget = {.max_iterations = iterations}});
    return planner.solve({1, 1}, {{9, 9}, tolerance});
  };
  // Past the crossing, a sample finds a parent only where the tree is still sparser than 0.15 m.
  const auto shrinking = solve(0, 20'000), held = solve(0.5, 20'000);
  const std::size_t shrinking_late = shrinking.stats.tree_size - solve(0, 10'000).stats.tree_size;
  const std::size_t held_late = held.stats.tree_size - solve(0.5, 10'000).stats.tree_size;
  MESSAGE("nodes: shrinking radius " << shrinking.stats.tree_size << " (" << shrinking_late << " in the last 10,000 iterations), min_radius 0.5 "
                                     << held.stats.tree_size << " (" << held_late << ")");
  CHECK(double(shrinking.stats.tree_size) < 2 * crossing);
  CHECK(shrinking_late < 500);  // of 10,000 samples
  CHECK(held_late > 8'000);
  REQUIRE(held.solved);
  MESSAGE("path length with the shrinking radius " << shrinking.cost << ", with min_radius 0.5 " << held.cost << ", optimum " << optimum);
  CHECK(held.cost >= optimum - 1e-9);
  CHECK(held.cost <= 1.02 * optimum);
  CHECK(held.cost < shrinking.cost);
  for (std::size_t i = 0; i + 1 < held.states.size(); ++i) {
    CHECK((held.states[i + 1] - held.states[i]).norm() >= ShortestMotionDiscModel::shortest);
  }
  // min_radius only raises the radius: at or below the schedule it changes nothing.
  const auto below = solve(0.1, 20'000);
  CHECK(below.states == shrinking.states);
  CHECK(below.stats.tree_size == shrinking.stats.tree_size);
  CHECK_THROWS_WITH_AS(ShortestMotionPlanner(lmp::test::disc_world_space(), {}, {}, {.min_radius = -1}),
                       "planner: min_radius must be finite and not negative", lmp::Error);
}
