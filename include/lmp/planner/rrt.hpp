// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/error.hpp>
#include <lmp/model/concepts.hpp>
#include <lmp/nearest/concepts.hpp>
#include <lmp/nearest/kd_tree.hpp>
#include <lmp/planner/budget.hpp>
#include <lmp/planner/core.hpp>
#include <lmp/planner/plan.hpp>
#include <lmp/random.hpp>
#include <lmp/space/concepts.hpp>

namespace lmp {

/// Run-time knobs of Rrt.
struct RrtParams {
  double range = 0.45;      ///< delta: the longest motion (metres, or the space's unit)
  double goal_bias = 0.05;  ///< chance of sampling the goal state
  double tau = 0.5;         ///< feasibility: an edge needs success probability > tau
  std::uint64_t seed = 0;   ///< same seed + same inputs => same plan
  Budget budget{.max_iterations = 100'000, .stop_at_first_solution = true};
};


/// RRT over local motions: Algorithm 1 of Guzzi et al. 2020. From the nearest tree node toward
/// a random sample (the goal with probability goal_bias), a motion of at most `range` is
/// estimated by the model and added if its success probability exceeds tau, with the edge
/// cost of its estimate. Node features are computed once, when a node is first expanded.
/// \note One planner per thread; the model and the space may be shared read-only.
template <ConfigurationSpace S, LocalMotionModel<S> M, EdgeCost C, class Nearest = KdTreeIndex<S>>
  requires NearestIndex<Nearest, S>
class Rrt {
 public:
  using State = typename S::State;

  Rrt(S space, M model, C cost, RrtParams params = {})
      : space_(std::move(space)), model_(std::move(model)), cost_(std::move(cost)), params_(params) {
    detail::check_tree_params(params.range, params.goal_bias, params.tau);
  }

  /// Plans from start toward the goal until the goal is reached or the budget ends.
  /// \throws lmp::Error if the start or the goal lies outside the space.
  Plan<State> solve(const State& start, const Goal<State>& goal) {
    detail::check_query(space_, start, goal);
    Rng rng(params_.seed);
    Nearest nearest(space_);
    std::vector<Node>& tree = tree_;
    tree.clear();
    Plan<State> plan;
    PlannerStats& stats = plan.stats;
    detail::BudgetTracker tracker(params_.budget);
    const auto add = [&](const State& q, std::size_t parent, MotionEstimate e, double edge_cost, double cost) {
      tree.push_back({q, parent, e, edge_cost, cost, std::nullopt});
      nearest.add(q);
      return tree.size() - 1;
    };
    add(start, 0, {1, 0}, 0, 0);
    std::optional<std::size_t> reached;
    if (reaches(space_, goal, start)) reached = 0;
    const auto progress = [&] {
      return PlanningProgress{.iterations = stats.iterations, .tree_size = tree.size(),
                              .best_cost = reached ? tree[*reached].cost : std::numeric_limits<double>::infinity()};
    };
    while (!tracker.exhausted(progress())) {
      ++stats.iterations;
      const State sample = detail::sample_with_goal_bias(space_, goal, params_.goal_bias, rng);
      const std::size_t from = nearest.nearest(sample);
      const State to = space_.steer(tree[from].state, sample, params_.range);
      const double length = space_.distance(tree[from].state, to);
      if (!(length > 0)) continue;
      Node& node = tree[from];
      if (!in_range(model_, node.state, to)) {
        ++stats.rejected_out_of_range;
        continue;
      }
      const MotionEstimate e = model_.estimate(detail::cached_features(node, model_, stats), node.state, to);
      ++stats.estimate_calls;
      if (!(e.success > params_.tau)) {
        ++stats.rejected_infeasible;
        continue;
      }
      const double edge_cost = cost_(e, length);
      const std::size_t added = add(to, from, e, edge_cost, tree[from].cost + edge_cost);
      if (!reached && reaches(space_, goal, to)) {
        reached = added;
        stats.first_solution_seconds = tracker.wall_seconds();
        stats.cost_trace.push_back({stats.iterations, stats.first_solution_seconds, tree[added].cost});
      }
    }
    stats.tree_size = tree.size();
    stats.seconds = tracker.wall_seconds();
    tracker.finish(progress());
    if (reached) detail::extract_path(tree, *reached, plan);
    return plan;
  }

  /// The edges of the last solve()'s tree.
  [[nodiscard]] std::vector<TreeEdge<State>> tree_edges() const { return detail::tree_edges(tree_); }

 private:
  struct Node {
    State state;
    std::size_t parent;
    MotionEstimate incoming;  ///< estimate of the edge from the parent
    double edge_cost;
    double cost;              ///< from the start
    std::optional<typename M::Features> features;
  };

  S space_;
  M model_;
  C cost_;
  RrtParams params_;
  std::vector<Node> tree_;
};

}  // namespace lmp
