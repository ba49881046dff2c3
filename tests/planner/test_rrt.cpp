// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>


#include <lmp/cost/edge_costs.hpp>
#include <lmp/nearest/linear.hpp>
#include <lmp/planner/rrt.hpp>

#include "fixtures/disc_world.hpp"

namespace {
using State = Eigen::Vector2d;
using Planner = lmp::Rrt<lmp::R2Space<double>, lmp::test::DiscModel, lmp::PathLength>;
const lmp::Goal<State> across{{9, 9}, 0.3};
}  // namespace

TEST_CASE("rrt: finds a path around the disc whose every edge is feasible and within range") {
  const lmp::test::DiscModel model;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    Planner planner(lmp::test::disc_world_space(), model, {}, {.range = 0.45, .seed = seed});
    const auto plan = planner.solve({1, 1}, across);
    REQUIRE(plan.solved);
    CHECK(plan.states.front() == State(1, 1));
    CHECK((plan.states.back() - across.state).norm() <= across.tolerance);
    double length = 0;
    for (std::size_t i = 0; i + 1 < plan.states.size(); ++i) {
      const State& a = plan.states[i];
      const State& b = plan.states[i + 1];
      CHECK((b - a).norm() <= 0.45 + 1e-12);
      // Independent check of the obstacle: sample each segment densely.
      for (int k = 0; k <= 100; ++k) CHECK((a + (b - a) * (k / 100.0) - model.centre).norm() > model.radius);
      CHECK(plan.edge_costs[i] == doctest::Approx((b - a).norm()));
      length += (b - a).norm();
    }
    CHECK(plan.cost == doctest::Approx(length));
    CHECK(plan.success_probability() == 1.0);
    CHECK(plan.expected_duration() == doctest::Approx(length / model.speed));
    // The straight line is blocked, so the path is longer than it.
    CHECK(length > (across.state - State(1, 1)).norm());
    CHECK(plan.stats.tree_size >= plan.states.size());
    CHECK(plan.stats.features_calls <= plan.stats.tree_size);  // once per expanded node at most
    CHECK(plan.stats.estimate_calls == plan.stats.tree_size - 1 + plan.stats.rejected_infeasible);
  }
}

TEST_CASE("rrt: the same seed gives the same plan; the kd-tree and brute force agree") {
  const auto space = lmp::test::disc_world_space();
  Planner a(space, {}, {}, {.seed = 9}), b(space, {}, {}, {.seed = 9});
  lmp::Rrt<lmp::R2Space<double>, lmp::test::DiscModel, lmp::PathLength, lmp::LinearIndex<lmp::R2Space<double>>> brute(
      space, {}, {}, {.seed = 9});
  const auto pa = a.solve({1, 1}, across), pb = b.solve({1, 1}, across), pc = brute.solve({1, 1}, across);
  CHECK(pa.states == pb.states);
  CHECK(pa.states == pc.states);
  Planner other(space, {}, {}, {.seed = 10});
  CHECK(other.solve({1, 1}, across).states != pa.states);
}

TEST_CASE("rrt: an unreachable goal ends the run at its budget, unsolved, with every candidate rejected") {
  // The goal lies inside the disc: no feasible edge reaches it.
  Planner planner(lmp::test::disc_world_space(), {}, {},
                  {.budget = {.max_iterations = 5000, .stop_at_first_solution = true}});
  const auto plan = planner.solve({1, 1}, {{5, 5}, 0.3});
  CHECK_FALSE(plan.solved);
  CHECK(plan.stats.iterations == 5000);
  CHECK(plan.stats.rejected_infeasible > 0);
  for (const auto& e : planner.tree_edges()) CHECK((e.to - Eigen::Vector2d(5, 5)).norm() > 2);
}

TEST_CASE("rrt: bad parameters, starts and goals raise lmp::Error") {
  const auto space = lmp::test::disc_world_space();
  CHECK_THROWS_WITH_AS(Planner(space, {}, {}, {.range = 0}), doctest::Contains("range"), lmp::Error);
  CHECK_THROWS_WITH_AS(Planner(space, {}, {}, {.tau = 1.0}), doctest::Contains("tau"), lmp::Error);
  CHECK_THROWS_WITH_AS(Planner(space, {}, {}, {.tau = -0.1}), doctest::Contains("tau"), lmp::Error);
  CHECK_THROWS_WITH_AS(Planner(space, {}, {}, {.goal_bias = 2}), doctest::Contains("goal bias"), lmp::Error);
  Planner planner(space, {}, {});
  CHECK_THROWS_WITH_AS((void)planner.solve({-1, 1}, across), doctest::Contains("start"), lmp::Error);
  CHECK_THROWS_WITH_AS((void)planner.solve({1, 1}, {{11, 1}, 0.3}), doctest::Contains("goal"), lmp::Error);
}

TEST_CASE("edge costs: survival risk, duration, length, count and weighted sums") {
  const lmp::MotionEstimate e{0.8, 2.5};
  CHECK(lmp::SurvivalRisk{}(e, 0.3) == doctest::Approx(-std::log(0.8)));
  CHECK(lmp::SurvivalRisk{}({0.0, 1}, 0.3) == std::numeric_limits<double>::infinity());
  CHECK(lmp::ExpectedDuration{}(e, 0.3) == 2.5);
  CHECK(lmp::PathLength{}(e, 0.3) == 0.3);
  CHECK(lmp::EdgeCount{}(e, 0.3) == 1);
  const lmp::WeightedSum<lmp::SurvivalRisk, lmp::ExpectedDuration> mix{.weight_a = 2, .weight_b = 0.1};
  CHECK(mix(e, 0.3) == doctest::Approx(-2 * std::log(0.8) + 0.25));
  // Risk plus a price per second; durations the regression puts below 0 (or NaN) cost nothing.
  const lmp::RiskAndDuration risk_and_time{.per_second = 0.1};
  CHECK(risk_and_time(e, 0.3) == doctest::Approx(-std::log(0.8) + 0.25));
  CHECK(risk_and_time({0.8, -1}, 0.3) == doctest::Approx(-std::log(0.8)));
  CHECK(risk_and_time({0.8, std::nan("")}, 0.3) == doctest::Approx(-std::log(0.8)));
  CHECK(lmp::RiskAndDuration{}({0.8, std::nan("")}, 0.3) == lmp::SurvivalRisk{}(e, 0.3));
  // Risk is additive: the sum over a path is minus the log of the product of probabilities.
  CHECK(lmp::SurvivalRisk{}({0.9, 0}, 0) + lmp::SurvivalRisk{}({0.5, 0}, 0) == doctest::Approx(-std::log(0.45)));
}
