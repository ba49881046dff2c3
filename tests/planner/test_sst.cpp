// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <cmath>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/nearest/linear.hpp>
#include <lmp/planner/sst.hpp>

#include "fixtures/wall_world.hpp"

namespace {
using lmp::Pose2;
using lmp::Twist;
using Planner = lmp::Sst<lmp::UnicycleSystem, lmp::test::WallModel, lmp::EdgeCount>;
const Pose2<double> start{1.0, 0.4, M_PI / 2};
const lmp::Goal<Pose2<double>> across{{1.0, 1.6, M_PI / 2}, 0.1};

// The unicycle's equations integrated numerically (RK4, 1,000 steps): an oracle independent of
// the closed-form arc.
Pose2<double> integrate(Pose2<double> q, const Twist& u, double seconds) {
  const int steps = 1000;
  const double h = seconds / steps;
  const auto f = [&](double theta) { return std::array{u.v * std::cos(theta), u.v * std::sin(theta)}; };
  for (int i = 0; i < steps; ++i) {
    const auto k1 = f(q.theta), k2 = f(q.theta + 0.5 * h * u.omega), k3 = k2, k4 = f(q.theta + h * u.omega);
    q.x += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
    q.y += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    q.theta += h * u.omega;
  }
  return q;
}

// Every edge is an admissible control and follows the unicycle's equations for 1 s.
void check_edges(const lmp::ControlPlan<Pose2<double>, Twist>& plan, const lmp::UnicycleSystem& system) {
  REQUIRE(plan.controls.size() + 1 == plan.states.size());
  for (std::size_t i = 0; i < plan.controls.size(); ++i) {
    CAPTURE(i);
    const Twist& u = plan.controls[i];
    CHECK(std::abs(std::abs(u.v) - 0.08) < 1e-15);
    CHECK(std::abs(u.omega) <= 0.5);
    CHECK(system.admissible(u));
    const Pose2<double> expected = integrate(plan.states[i], u, 1.0);
    CHECK(plan.states[i + 1].x == doctest::Approx(expected.x).epsilon(1e-9));
    CHECK(plan.states[i + 1].y == doctest::Approx(expected.y).epsilon(1e-9));
    CHECK(std::abs(lmp::angle_difference(plan.states[i + 1].theta, expected.theta)) < 1e-9);
  }
}
}  // namespace

TEST_CASE("unicycle arcs: closed form equals the integrated equations, also for omega -> 0") {
  for (const Twist u : {Twist{0.08, 0.5}, Twist{-0.08, -0.3}, Twist{0.08, 0.0}, Twist{0.08, 1e-9}, Twist{-0.08, 3.0}}) {
    CAPTURE(u.omega);
    const Pose2<double> q{0.3, -0.2, 2.9};
    const auto a = lmp::unicycle_arc(q, u, 1.0), b = integrate(q, u, 1.0);
    CHECK(a.x == doctest::Approx(b.x).epsilon(1e-12));
    CHECK(a.y == doctest::Approx(b.y).epsilon(1e-12));
    CHECK(std::abs(lmp::angle_difference(a.theta, b.theta)) < 1e-12);
  }
  const auto system = lmp::test::room_system();
  lmp::Rng rng(3);
  int backward = 0;
  for (int i = 0; i < 1000; ++i) {
    const Twist u = system.sample_control(rng);
    CHECK(system.admissible(u));
    backward += u.v < 0;
  }
  CHECK(backward > 400);
  CHECK(backward < 600);
  lmp::UnicycleSystem forward(system.space(), {.forward_only = true});
  for (int i = 0; i < 100; ++i) CHECK(forward.sample_control(rng).v > 0);
  CHECK_FALSE(system.admissible({0.05, 0}));
  CHECK_FALSE(system.admissible({0.08, 0.6}));
  CHECK_THROWS_AS(lmp::UnicycleSystem(system.space(), {.speed = -1}), lmp::Error);
}

TEST_CASE("sst: reaches the goal in an empty room and through a wall's opening") {
  const auto system = lmp::test::room_system();
  for (const bool wall : {false, true}) {
    CAPTURE(wall);
    const lmp::test::WallModel model{.wall = wall};
    Planner planner(system, model, {}, {.seed = 4, .budget = {.max_iterations = 20'000}});
    const auto plan = planner.solve(start, across);
    REQUIRE(plan.solved);
    CHECK(plan.states.front() == start);
    CHECK(std::hypot(plan.states.back().x - 1.0, plan.states.back().y - 1.6) <= 0.1);
    check_edges(plan, system);
    // An independent look at the wall: no state of the path, sampled along each arc, is in it.
    for (std::size_t i = 0; i < plan.controls.size(); ++i) {
      for (int k = 0; k <= 100; ++k) {
        const auto p = integrate(plan.states[i], plan.controls[i], k / 100.0);
        CHECK_FALSE(model.in_wall(p.x, p.y));
      }
    }
    // Cost: one per edge, at least the straight distance at 8 cm per second.
    CHECK(plan.cost == double(plan.controls.size()));
    CHECK(plan.cost >= std::floor((1.6 - 0.4 - 0.1) / 0.08));
    CHECK(plan.success_probability() == 1.0);
    CHECK(plan.stats.pruned > 0);  // witnesses remove dominated nodes
    CHECK(plan.stats.tree_size < plan.stats.iterations);
    CHECK(plan.stats.features_calls <= plan.stats.iterations);
    CHECK(plan.stats.estimate_calls + plan.stats.rejected_out_of_range == plan.stats.iterations * 10);
  }
}

TEST_CASE("sst: an anytime plan improves with iterations; the same seed gives the same plan") {
  const auto system = lmp::test::room_system();
  const lmp::Goal<Pose2<double>> corner{{1.8, 0.4, 0}, 0.1};
  const auto cost_after = [&](std::size_t iterations, std::uint64_t seed) {
    Planner planner(system, {.wall = false}, {}, {.seed = seed, .budget = {.max_iterations = iterations}});
    return planner.solve(start, corner);
  };
  const auto short_run = cost_after(3000, 1), long_run = cost_after(30'000, 1);
  REQUIRE(short_run.solved);
  REQUIRE(long_run.solved);
  CHECK(long_run.cost <= short_run.cost);
  const auto& trace = long_run.stats.cost_trace;
  REQUIRE(!trace.empty());
  for (std::size_t i = 1; i < trace.size(); ++i) CHECK(trace[i].cost < trace[i - 1].cost);
  CHECK(trace.back().cost == long_run.cost);
  const auto again = cost_after(3000, 1);
  CHECK(again.states == short_run.states);
  CHECK(again.controls == short_run.controls);
  // The brute-force index gives the same plan as the kd-tree.
  lmp::Sst<lmp::UnicycleSystem, lmp::test::WallModel, lmp::EdgeCount, lmp::LinearIndex<lmp::Se2Space<double>>> brute(
      system, {.wall = false}, {}, {.seed = 1, .budget = {.max_iterations = 3000}});
  CHECK(brute.solve(start, corner).controls == short_run.controls);
  // A heading tolerance is honoured.
  lmp::Goal<Pose2<double>> facing = corner;
  facing.heading_tolerance = 0.3;
  Planner planner(system, {.wall = false}, {}, {.seed = 2, .budget = {.max_iterations = 30'000, .stop_at_first_solution = true}});
  const auto plan = planner.solve(start, facing);
  REQUIRE(plan.solved);
  CHECK(std::abs(lmp::angle_difference(plan.states.back().theta, 0.0)) <= 0.3);
}

TEST_CASE("sst: a closed wall leaves the goal unreached; bad parameters raise lmp::Error") {
  const auto system = lmp::test::room_system();
  Planner closed(system, {.opening = 0}, {}, {.budget = {.max_iterations = 5000}});
  const auto plan = closed.solve(start, across);
  CHECK(plan.stats.iterations == 5000);
  CHECK_FALSE(plan.solved);
  CHECK(plan.stats.rejected_infeasible > 0);
  for (const auto& e : closed.tree_edges()) CHECK(e.to.y < 1.0);
  CHECK_THROWS_WITH_AS(Planner(system, {}, {}, {.controls = 0}), doctest::Contains("control"), lmp::Error);
  CHECK_THROWS_WITH_AS(Planner(system, {}, {}, {.pruning_radius = -1}), doctest::Contains("pruning radius"), lmp::Error);
  CHECK_THROWS_WITH_AS(Planner(system, {}, {}, {.tau = 1}), doctest::Contains("tau"), lmp::Error);
  Planner planner(system, {}, {});
  CHECK_THROWS_WITH_AS((void)planner.solve({3, 1, 0}, across), doctest::Contains("start"), lmp::Error);
}
