// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// RRT* with the survival risk on a field of known risk, against Dijkstra on a fine grid with
// the same edge rule.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <vector>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/planner/rrt_star.hpp>

#include "fixtures/disc_world.hpp"

namespace {
using State = Eigen::Vector2d;

// Risk per metre: a low floor and a risky hill in the middle of [0, 10]^2. A motion survives
// with p = exp(-integral of the risk along its segment) (Gauss-Legendre, 8 points, which is
// exact to ~1e-9 on these smooth segments of <= 0.5 m).
struct RiskField {
  using Features = char;
  [[nodiscard]] static double density(const State& x) { return 0.05 + 0.5 * std::exp(-0.5 * (x - State(5, 5)).squaredNorm()); }
  [[nodiscard]] static double risk(const State& a, const State& b) {
    static constexpr double nodes[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
    static constexpr double weights[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
    double sum = 0;
    for (int i = 0; i < 4; ++i) {
      for (const double s : {-nodes[i], nodes[i]}) sum += weights[i] * density(a + 0.5 * (1 + s) * (b - a));
    }
    return 0.5 * sum * (b - a).norm();
  }
  [[nodiscard]] Features features(const State&) const { return 0; }
  [[nodiscard]] lmp::MotionEstimate estimate(Features, const State& a, const State& b) const {
    return {std::exp(-risk(a, b)), 0};
  }
};

// Dijkstra on the grid of spacing h over [0, 10]^2, each node joined to the neighbours (dx, dy)
// with |dx|, |dy| <= 3 and gcd 1 (32 directions), edge cost = the same risk integral (chained
// along the edge in pieces of <= 0.5 m so that the quadrature stays as exact).
double dijkstra(State start, State goal, double h) {
  const int n = int(std::lround(10 / h)) + 1;
  const auto id = [n](int i, int j) { return std::size_t(i) * std::size_t(n) + std::size_t(j); };
  const auto at = [h](int i, int j) { return State(i * h, j * h); };
  std::vector<std::pair<int, int>> moves;
  for (int dx = -3; dx <= 3; ++dx) {
    for (int dy = -3; dy <= 3; ++dy) {
      if ((dx || dy) && std::gcd(dx, dy) == 1) moves.push_back({dx, dy});
    }
  }
  std::vector<double> best(std::size_t(n) * std::size_t(n), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int si = int(std::lround(start.x() / h)), sj = int(std::lround(start.y() / h));
  best[id(si, sj)] = 0;
  open.push({0, id(si, sj)});
  while (!open.empty()) {
    const auto [c, k] = open.top();
    open.pop();
    if (c > best[k]) continue;
    const int i = int(k / std::size_t(n)), j = int(k % std::size_t(n));
    for (const auto& [dx, dy] : moves) {
      const int a = i + dx, b = j + dy;
      if (a < 0 || b < 0 || a >= n || b >= n) continue;
      const double next = c + RiskField::risk(at(i, j), at(a, b));
      if (next < best[id(a, b)]) best[id(a, b)] = next, open.push({next, id(a, b)});
    }
  }
  return best[id(int(std::lround(goal.x() / h)), int(std::lround(goal.y() / h)))];
}
}  // namespace

TEST_CASE("rrt* with the survival risk approaches Dijkstra's cost on a fine grid; p = exp(-cost)") {
  const double grid = dijkstra({1, 1}, {9, 9}, 0.1);
  const double straight = RiskField::risk({1, 1}, {9, 9});
  lmp::RrtStar<lmp::R2Space<double>, RiskField, lmp::SurvivalRisk> planner(
      lmp::test::disc_world_space(), {}, {}, {.range = 0.45, .tau = 0.5, .seed = 11, .budget = {.max_iterations = 20'000}});
  const auto plan = planner.solve({1, 1}, {{9, 9}, 0.02});
  REQUIRE(plan.solved);
  MESSAGE("rrt* risk " << plan.cost << ", dijkstra on a 0.1 m grid " << grid << ", straight line " << straight);
  CHECK(grid < 0.9 * straight);  // the detour around the hill is worth it: the problem is not trivial
  CHECK(std::abs(plan.cost - grid) <= 0.03 * grid);
  CHECK(plan.success_probability() == doctest::Approx(std::exp(-plan.cost)).epsilon(1e-12));
  double sum = 0;
  for (std::size_t i = 0; i < plan.edge_costs.size(); ++i) {
    CHECK(plan.edge_costs[i] == doctest::Approx(-std::log(plan.estimates[i].success)));
    CHECK(plan.estimates[i].success > 0.5);
    sum += plan.edge_costs[i];
  }
  CHECK(plan.cost == doctest::Approx(sum));
  const auto& trace = plan.stats.cost_trace;
  for (std::size_t i = 1; i < trace.size(); ++i) CHECK(trace[i].cost < trace[i - 1].cost);
}
