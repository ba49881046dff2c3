// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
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

namespace lmp {

/// Run-time knobs of RrtStar.
struct RrtStarParams {
  double range = 0.45;      ///< the longest motion
  double goal_bias = 0.05;  ///< chance of sampling the goal state
  double tau = 0.5;         ///< feasibility: an edge needs success probability > tau
  double gamma = 10;        ///< rewiring radius r(n) = min(range, max(min_radius, gamma (log n / n)^(1/d)))
  /// The rewiring radius never shrinks below this (any floor keeps RRT*'s guarantee, which asks
  /// only that r(n) not fall faster than the schedule). A model that estimates no motion shorter
  /// than m (the rover's 0.15 m) needs a floor above m: with r(n) below m no new state has a
  /// candidate parent and the tree stops growing. The rover setups rewire within the whole range.
  double min_radius = 0;
  std::uint64_t seed = 0;
  Budget budget{.max_iterations = 10'000};
};

/// RRT* over local motions (Karaman & Frazzoli 2011, Alg. 6): each new state takes the parent
/// that minimises its cost among the neighbours within r(n) = min(range, max(min_radius,
/// gamma (log n / n)^(1/d))) (their Thm. 38 asks gamma > (2 (1 + 1/d))^(1/d) (free volume /
/// unit-ball volume)^(1/d)), then becomes the parent of the neighbours it makes cheaper. Only
/// edges with success > tau count; since r(n) <= range, no candidate is too long for the model
/// (the model's in_range rule still refuses those too short). Node features
/// are computed once per node, and the rewiring estimates go through the model's batched path.
/// In a space whose states record how they are reached (`arrive`, e.g. the heading of travel of
/// TravelHeadingSpace), a node's state follows its parent, and rewiring re-estimates what that
/// changes (see rewire()). Anytime: it keeps the best solution until the budget ends.
/// \note One planner per thread.
template <ConfigurationSpace S, LocalMotionModel<S> M, EdgeCost C, class Nearest = KdTreeIndex<S>>
  requires NearestIndex<Nearest, S>
class RrtStar {
 public:
  using State = typename S::State;

  RrtStar(S space, M model, C cost, RrtStarParams params = {})
      : space_(std::move(space)), model_(std::move(model)), cost_(std::move(cost)), params_(params) {
    detail::check_tree_params(params.range, params.goal_bias, params.tau);
    if (!std::isfinite(params.gamma) || !(params.gamma > 0)) throw Error("planner: gamma must be finite and positive");
    if (!std::isfinite(params.min_radius) || !(params.min_radius >= 0)) {
      throw Error("planner: min_radius must be finite and not negative");
    }
  }

  /// The edges of the last solve()'s tree.
  [[nodiscard]] std::vector<TreeEdge<State>> tree_edges() const { return detail::tree_edges(tree_); }

  /// Plans from start toward the goal until the budget ends; the plan is the cheapest path
  /// into the goal region found. \throws lmp::Error if the start or the goal lies outside the space.
  Plan<State> solve(const State& start, const Goal<State>& goal) {
    detail::check_query(space_, start, goal);
    Rng rng(params_.seed);
    Nearest nearest(space_);
    tree_.clear();
    Plan<State> plan;
    PlannerStats& stats = plan.stats;
    detail::BudgetTracker tracker(params_.budget);
    add(nearest, start, {0, {1, 0}, 0});
    std::vector<std::size_t> goal_nodes;
    if (reaches(space_, goal, start)) goal_nodes.push_back(0);
    double best = goal_nodes.empty() ? std::numeric_limits<double>::infinity() : 0.0;
    const auto progress = [&] { return PlanningProgress{.iterations = stats.iterations, .tree_size = tree_.size(), .best_cost = best}; };
    while (!tracker.exhausted(progress())) {
      ++stats.iterations;
      const State sample = detail::sample_with_goal_bias(space_, goal, params_.goal_bias, rng);
      const std::size_t closest = nearest.nearest(sample);
      const State q = space_.steer(tree_[closest].state, sample, params_.range);
      if (!(space_.distance(tree_[closest].state, q) > 0)) continue;
      neighbours(nearest, q, closest);
      const auto edge = choose_parent(q, stats);
      if (!edge) continue;
      const std::size_t added = add(nearest, detail::arrival(space_, tree_[edge->from].state, q), *edge);
      rewire(added, stats);
      if (reaches(space_, goal, q)) {
        goal_nodes.push_back(added);
        if (std::isnan(stats.first_solution_seconds)) stats.first_solution_seconds = tracker.wall_seconds();
      }
      // Rewiring may have made any goal node cheaper, not only the new one.
      double now_best = best;
      for (const std::size_t g : goal_nodes) now_best = std::min(now_best, tree_[g].cost);
      if (now_best < best) {
        best = now_best;
        stats.cost_trace.push_back({stats.iterations, tracker.wall_seconds(), best});
      }
    }
    stats.tree_size = tree_.size();
    stats.seconds = tracker.wall_seconds();
    tracker.finish(progress());
    if (!goal_nodes.empty()) {
      const auto cheapest = std::min_element(goal_nodes.begin(), goal_nodes.end(),
                                             [&](std::size_t a, std::size_t b) { return tree_[a].cost < tree_[b].cost; });
      detail::extract_path(tree_, *cheapest, plan);
    }
    return plan;
  }

 private:
  struct Node {
    State state;
    std::size_t parent;
    MotionEstimate incoming;
    double edge_cost;
    double cost;
    std::vector<std::size_t> children;
    std::optional<typename M::Features> features;
  };

  /// An edge into a state: from which node, its estimate and its cost.
  struct Edge {
    std::size_t from;
    MotionEstimate estimate;
    double cost;
  };

  std::size_t add(Nearest& nearest, const State& q, const Edge& in) {
    const double cost = tree_.empty() ? 0.0 : tree_[in.from].cost + in.cost;
    tree_.push_back({q, in.from, in.estimate, in.cost, cost, {}, std::nullopt});
    nearest.add(q);
    const std::size_t id = tree_.size() - 1;
    if (id != 0) tree_[in.from].children.push_back(id);
    return id;
  }

  // The nodes within r(n) = min(range, max(min_radius, gamma (log n / n)^(1/d))) of q, and the
  // closest node always (within range: a candidate parent, unless the model's shortest motion
  // is longer than the distance).
  void neighbours(const Nearest& nearest, const State& q, std::size_t closest) {
    constexpr double d = S::dimension;
    const double n = double(tree_.size());
    const double schedule = params_.gamma * std::pow(std::log(n + 1) / (n + 1), 1 / d);
    const double radius = std::min(params_.range, std::max(params_.min_radius, schedule));
    nearest.within(q, radius, near_);
    if (std::find(near_.begin(), near_.end(), closest) == near_.end()) near_.push_back(closest);
  }

  // The cheapest feasible edge into q from the neighbours. A neighbour already as costly as the
  // best so far cannot win (edge costs are non-negative) and is not estimated.
  std::optional<Edge> choose_parent(const State& q, PlannerStats& stats) {
    std::optional<Edge> best;
    double best_cost = std::numeric_limits<double>::infinity();
    // Neighbours whose features are known go first: the best edge among them may spare the
    // trunk pass of a neighbour that then cannot win. The order decides only between exact ties.
    parents_.clear();
    for (const bool cached : {true, false}) {
      for (const std::size_t i : near_) {
        if (tree_[i].features.has_value() == cached) parents_.push_back(i);
      }
    }
    for (const std::size_t i : parents_) {
      if (tree_[i].cost >= best_cost) continue;
      if (!in_range(model_, tree_[i].state, q)) {
        ++stats.rejected_out_of_range;
        continue;
      }
      const MotionEstimate e = model_.estimate(features(i, stats), tree_[i].state, q);
      ++stats.estimate_calls;
      if (!(e.success > params_.tau)) {
        ++stats.rejected_infeasible;
        continue;
      }
      const double c = cost_(e, space_.distance(tree_[i].state, q));
      if (tree_[i].cost + c < best_cost) best = Edge{i, e, c}, best_cost = tree_[i].cost + c;
    }
    return best;
  }

  // The new node q becomes the parent of the neighbours it makes strictly cheaper; their edges
  // from q are estimated in one batch. Strictly cheaper only: an ancestor of q costs no more
  // than q, so no cycle can form.
  void rewire(std::size_t q, PlannerStats& stats) {
    rewired_.clear();
    targets_.clear();
    for (const std::size_t i : near_) {
      if (i == tree_[q].parent || tree_[i].cost <= tree_[q].cost) continue;  // q cannot make it cheaper
      if (!in_range(model_, tree_[q].state, tree_[i].state)) {
        ++stats.rejected_out_of_range;
        continue;
      }
      rewired_.push_back(i);
      targets_.push_back(tree_[i].state);
    }
    if (targets_.empty()) return;
    estimates_.resize(targets_.size());
    estimate_all<M, State, State>(model_, features(q, stats), tree_[q].state, targets_, estimates_);
    stats.estimate_calls += targets_.size();
    for (std::size_t k = 0; k < rewired_.size(); ++k) {
      const std::size_t i = rewired_[k];
      if (!(estimates_[k].success > params_.tau)) {
        ++stats.rejected_infeasible;
        continue;
      }
      const double c = cost_(estimates_[k], space_.distance(tree_[q].state, tree_[i].state));
      if (!(tree_[q].cost + c < tree_[i].cost)) continue;
      if constexpr (arrival_dependent) {
        rewire_arriving(i, {q, estimates_[k], c}, stats);
      } else {
        reparent(i, {q, estimates_[k], c});
        ++stats.rewires;
      }
    }
  }

  // Where a state depends on its parent (the heading of travel), moving node i under q changes
  // i's state, so the edges from i to its children, estimated from i's old state, must be
  // estimated again from the new one (their own states, and so everything below them, depend
  // only on i's position, which stays). The rewire is made only if every child's edge stays
  // feasible and no child becomes more costly: then every node's cost is again the sum of edge
  // costs estimated from the states on its path, costs only fall (so goal costs never rise and a
  // node's ancestors stay cheaper than it, keeping the tree a tree), and the subtree's costs
  // move by their child's change.
  void rewire_arriving(std::size_t i, const Edge& in, PlannerStats& stats) {
    const State moved = detail::arrival(space_, tree_[in.from].state, tree_[i].state);
    const double new_cost = tree_[in.from].cost + in.cost;
    const auto& children = tree_[i].children;
    child_targets_.clear();
    for (const std::size_t c : children) child_targets_.push_back(tree_[c].state);
    std::optional<typename M::Features> features;
    if (!children.empty()) {
      features = model_.features(moved);
      ++stats.features_calls;
      child_estimates_.resize(children.size());
      estimate_all<M, State, State>(model_, *features, moved, child_targets_, child_estimates_);
      stats.estimate_calls += children.size();
      child_costs_.clear();
      for (std::size_t k = 0; k < children.size(); ++k) {
        const std::size_t c = children[k];
        const bool feasible = in_range(model_, moved, tree_[c].state) && child_estimates_[k].success > params_.tau;
        const double edge = feasible ? cost_(child_estimates_[k], space_.distance(moved, tree_[c].state)) : 0.0;
        if (!feasible || new_cost + edge > tree_[c].cost) {
          ++stats.rejected_rewires;
          return;  // a child would lose its edge or its cost: keep i where it is
        }
        child_costs_.push_back(edge);
      }
    }
    tree_[i].state = moved;
    tree_[i].features = std::move(features);  // none when i has no children yet: computed when asked
    for (std::size_t k = 0; k < children.size(); ++k) {
      tree_[children[k]].incoming = child_estimates_[k];
      tree_[children[k]].edge_cost = child_costs_[k];
    }
    ++stats.rewires;
    stats.rewires_with_children += !children.empty();
    reparent(i, in);
  }

  const typename M::Features& features(std::size_t i, PlannerStats& stats) {
    return detail::cached_features(tree_[i], model_, stats);
  }

  // Moves node i under new_parent and updates the costs of its whole subtree.
  void reparent(std::size_t i, const Edge& in) {
    auto& siblings = tree_[tree_[i].parent].children;
    siblings.erase(std::find(siblings.begin(), siblings.end(), i));
    tree_[i].parent = in.from;
    tree_[i].incoming = in.estimate;
    tree_[i].edge_cost = in.cost;
    tree_[in.from].children.push_back(i);
    std::vector<std::size_t> stack{i};
    while (!stack.empty()) {
      const std::size_t j = stack.back();
      stack.pop_back();
      tree_[j].cost = tree_[tree_[j].parent].cost + tree_[j].edge_cost;
      stack.insert(stack.end(), tree_[j].children.begin(), tree_[j].children.end());
    }
  }

  static constexpr bool arrival_dependent = detail::ArrivalDependentSpace<S>;

  S space_;
  M model_;
  C cost_;
  RrtStarParams params_;
  std::vector<Node> tree_;
  // Scratch of one iteration, kept to reuse its memory.
  std::vector<std::size_t> near_, parents_, rewired_;
  std::vector<State> targets_, child_targets_;
  std::vector<MotionEstimate> estimates_, child_estimates_;
  std::vector<double> child_costs_;
};

}  // namespace lmp
