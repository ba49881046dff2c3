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
