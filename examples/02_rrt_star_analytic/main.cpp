// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// RRT* over the plane with an analytic local-motion model: how to write a model of your own.
// The model says how likely a straight motion is to succeed (here: a risky hill in the middle
// of the map); the planner minimises the survival risk -log p, so the path it returns is the
// one most likely to succeed, and its success probability is exp(-cost).
//
//   lmp_example_rrt_star_analytic [SECONDS [ITERATIONS]]   (whichever ends first; exit 3: no path)
#include <lmp/cost/edge_costs.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/space/r2.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace {
// A model needs Features (what it precomputes per tree node: nothing here), features(q) and
// estimate(features, q1, q2).
struct RiskyHill {
  using Features = char;
  [[nodiscard]] Features features(const Eigen::Vector2d&) const { return 0; }
  [[nodiscard]] lmp::MotionEstimate estimate(Features, const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    // Risk per metre, integrated along the segment with the midpoint rule.
    double risk = 0;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector2d p = a + (b - a) * ((k + 0.5) / 8);
      risk += 0.05 + 0.5 * std::exp(-0.5 * (p - Eigen::Vector2d(5, 5)).squaredNorm());
    }
    const double length = (b - a).norm();
    return {std::exp(-risk / 8 * length), length / 0.3};  // success, duration at 0.3 m/s
  }
};

// The whole configuration, at compile time.
using Space = lmp::R2Space<double>;
using Model = RiskyHill;
using Cost = lmp::SurvivalRisk;
using Planner = lmp::RrtStar<Space, Model, Cost>;
}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 2.0;
  const std::size_t iterations = argc > 2 ? std::size_t(std::atoll(argv[2])) : std::numeric_limits<std::size_t>::max();
  std::printf("configuration: RrtStar<R2Space, RiskyHill (analytic), SurvivalRisk>, range 0.45, tau 0.5, %.1f s\n",
              seconds);
  Planner planner(Space(lmp::Box<double, 2>({0, 0}, {10, 10})), Model{}, Cost{},
                  {.range = 0.45, .tau = 0.5, .seed = 1, .budget = {.max_iterations = iterations, .max_wall_seconds = seconds}});
  const auto plan = planner.solve({1, 1}, {{9, 9}, 0.3});
  const auto& s = plan.stats;
  std::printf("%zu iterations, %zu nodes, %zu estimates\n", s.iterations, s.tree_size, s.estimate_calls);
  if (!plan.solved) {
    std::printf("no path found\n");
    return 3;
  }
  std::printf("path of %zu motions: success probability %.3f, expected duration %.1f s\n", plan.estimates.size(),
              plan.success_probability(), plan.expected_duration());
}
