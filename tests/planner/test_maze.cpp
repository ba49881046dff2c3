// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <algorithm>
#include <array>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/planner/rrt.hpp>

#include "fixtures/disc_world.hpp"

namespace {
using State = Eigen::Vector2d;

// A serpentine maze in [0, 10]^2: walls 0.2 m thick at x = 2, 4, 6, 8, open alternately at
// the top and at the bottom (1.5 m gaps). A segment that touches a wall fails (p = 0).
struct Maze {
  using Features = char;
  struct Wall {
    double x, y0, y1;
  };
  static constexpr std::array<Wall, 4> walls{{{2, 0, 8.5}, {4, 1.5, 10}, {6, 0, 8.5}, {8, 1.5, 10}}};
  [[nodiscard]] static bool blocked(const State& p) {
    return std::any_of(walls.begin(), walls.end(),
                       [&](const Wall& w) { return std::abs(p.x() - w.x) <= 0.1 && p.y() >= w.y0 && p.y() <= w.y1; });
  }
  [[nodiscard]] Features features(const State&) const { return 0; }
  // Whether the segment [a, b] meets the wall's rectangle (Liang-Barsky clipping: exact).
  [[nodiscard]] static bool crosses(const State& a, const State& b, const Wall& w) {
    const State d = b - a;
    double t0 = 0, t1 = 1;
    const auto clip = [&](double p, double q) {  // keep the part where p t <= q
      if (p == 0) return q >= 0;
      const double t = q / p;
      if (p < 0) t0 = std::max(t0, t);
      else t1 = std::min(t1, t);
      return t0 <= t1;
    };
    return clip(-d.x(), a.x() - (w.x - 0.1)) && clip(d.x(), w.x + 0.1 - a.x()) && clip(-d.y(), a.y() - w.y0) &&
           clip(d.y(), w.y1 - a.y());
  }
  [[nodiscard]] lmp::MotionEstimate estimate(Features, const State& a, const State& b) const {
    const bool hit = std::any_of(walls.begin(), walls.end(), [&](const Wall& w) { return crosses(a, b, w); });
    return {hit ? 0.0 : 1.0, 0};
  }
};
}  // namespace

TEST_CASE("rrt solves a serpentine maze for all 20 seeds within its iteration budget (the README's claim)") {
  int solved = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    lmp::Rrt<lmp::R2Space<double>, Maze, lmp::PathLength> planner(lmp::test::disc_world_space(), {}, {},
                                                                 {.seed = seed, .budget = {.max_iterations = 60'000, .stop_at_first_solution = true}});
    const auto plan = planner.solve({1, 1}, {{9, 9}, 0.3});
    if (!plan.solved) continue;
    ++solved;
    // Independent check, at 1 mm: no segment crosses a wall.
    bool clear = true;
    for (std::size_t i = 0; i + 1 < plan.states.size(); ++i) {
      for (int k = 0; k <= 450; ++k) clear = clear && !Maze::blocked(plan.states[i] + (plan.states[i + 1] - plan.states[i]) * (k / 450.0));
    }
    CHECK(clear);
    CHECK(plan.cost > 4 * 7.0);  // four wall passages force at least ~7 m of travel each
  }
  MESSAGE("solved " << solved << " of 20");
  CHECK(solved == 20);
}
