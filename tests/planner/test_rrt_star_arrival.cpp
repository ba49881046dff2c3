// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// RRT* over states that depend on their parent (the heading of travel): after any run, every
// node's heading is its direction of travel, and every cost in the tree equals the sum of edge
// costs estimated afresh from the states on its path (the brute-force oracle).
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <utility>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/space/travel_heading.hpp>

namespace {
using lmp::Pose2;

// A model in which headings matter: turning costs success and time, and a hump in the middle
// of the box is risky to cross. Its features are the pose itself, so the planner must hand it
// the right one.
struct TurningModel {
  using Features = Pose2<double>;
  [[nodiscard]] Features features(const Pose2<double>& q) const { return q; }
  [[nodiscard]] lmp::MotionEstimate estimate(const Features& f, const Pose2<double>& q1, const Pose2<double>& q2) const {
    REQUIRE(f == q1);
    const Eigen::Vector2d d = q2.position() - q1.position();
    const double turn = std::abs(lmp::angle_difference(q1.theta, std::atan2(d.y(), d.x())));
    const double hump = std::exp(-(q2.position() - Eigen::Vector2d(2, 2)).squaredNorm() / 0.5);
    return {0.99 - 0.25 * turn / M_PI - 0.5 * hump, d.norm() / 0.3 + turn};
  }
};

// The path costs from the root, recomputed from the tree's states alone.
template <class Planner>
void check_costs_from_scratch(const Planner& planner, const lmp::TravelHeadingSpace<>& space, const Pose2<double>& start,
                              double tau) {
  const TurningModel model;
  const lmp::SurvivalRisk risk;
  const auto edges = planner.tree_edges();
  std::map<std::pair<double, double>, double> cost{{{start.x, start.y}, 0.0}};
  for (const auto& e : edges) cost[{e.to.x, e.to.y}] = e.cost;
  REQUIRE(cost.size() == edges.size() + 1);  // positions are distinct
  for (const auto& e : edges) {
    const auto arrived = space.arrive(e.from, e.to);
    CHECK(e.to.theta == arrived.theta);
    const auto fresh = model.estimate(model.features(e.from), e.from, e.to);
    CHECK(fresh.success == e.success);
    CHECK(e.success > tau);
    const double expected = cost.at({e.from.x, e.from.y}) + risk(fresh, 0);
    CHECK(e.cost == doctest::Approx(expected).epsilon(1e-12));
  }
}
}  // namespace

TEST_CASE("rrt* arrival headings: every heading is the direction of travel and every cost matches a fresh estimate") {
  const lmp::TravelHeadingSpace<> space(lmp::Box<double, 2>({0, 0}, {4, 4}));
  const Pose2<double> start{0.5, 0.5, 0.3};
  // min_radius 0.5: the rover setups' rewiring within the whole range, far more rewires
  for (const auto& run : {std::pair{1u, 0.0}, {2u, 0.0}, {3u, 0.0}, {4u, 0.5}}) {
    const std::uint64_t seed = run.first;  // not a structured binding: clang 14 cannot capture one
    const double min_radius = run.second;
    CAPTURE(seed);
    CAPTURE(min_radius);
    lmp::RrtStar<lmp::TravelHeadingSpace<>, TurningModel, lmp::SurvivalRisk> planner(
        space, {}, {}, {.range = 0.5, .tau = 0.3, .min_radius = min_radius, .seed = seed, .budget = {.max_iterations = 1500}});
    const auto plan = planner.solve(start, {{3.5, 3.5, 0}, 0.3});
    REQUIRE(plan.solved);
    check_costs_from_scratch(planner, space, start, 0.3);
    CHECK(plan.stats.rejected_rewires > 0);       // the rule was needed
    CHECK(plan.stats.rewires_with_children > 0);  // and children were re-estimated
    // The plan itself: its headings are its directions of travel, its cost the sum of fresh risks.
    double total = 0;
    for (std::size_t k = 0; k + 1 < plan.states.size(); ++k) {
      CHECK(plan.states[k + 1] == space.arrive(plan.states[k], plan.states[k + 1]));
      total += lmp::SurvivalRisk{}(TurningModel{}.estimate(plan.states[k], plan.states[k], plan.states[k + 1]), 0);
    }
    CHECK(plan.cost == doctest::Approx(total).epsilon(1e-12));
  }
}
