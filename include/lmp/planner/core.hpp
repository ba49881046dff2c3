// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/planner/plan.hpp>
#include <lmp/random.hpp>

// What every tree planner shares: checks of its parameters and queries, goal-biased sampling,
// per-node feature caching, path extraction and the tree's edges for pictures.

namespace lmp::detail {

/// The checks every planner makes on its goal bias and tau. \throws lmp::Error naming the knob.
inline void check_sampling_params(double goal_bias, double tau) {
  if (!(goal_bias >= 0 && goal_bias <= 1)) throw Error("planner: goal bias must be in [0, 1], got " + std::to_string(goal_bias));
  if (!(tau >= 0 && tau < 1)) throw Error("planner: tau must be in [0, 1), got " + std::to_string(tau));
}

/// The checks of the geometric planners: also the range. \throws lmp::Error naming the knob.
inline void check_tree_params(double range, double goal_bias, double tau) {
  if (!std::isfinite(range) || !(range > 0)) throw Error("planner: range must be finite and positive, got " + std::to_string(range));
  check_sampling_params(goal_bias, tau);
}

/// The checks every planner makes on a query. \throws lmp::Error naming start or goal.
template <class Space, class State>
void check_query(const Space& space, const State& start, const Goal<State>& goal) {
  if (!space.contains(start)) throw Error("planner: the start lies outside the space's bounds");
  if (!space.contains(goal.state)) throw Error("planner: the goal lies outside the space's bounds");
  if (!(goal.tolerance >= 0)) throw Error("planner: the goal tolerance must be non-negative");
  if (!(goal.heading_tolerance >= 0)) throw Error("planner: the goal's heading tolerance must be non-negative");
  if constexpr (!PoseState<State>) {
    if (goal.heading_tolerance < std::numeric_limits<double>::infinity()) {
      throw Error("planner: a goal heading tolerance needs states with a heading (see PoseState)");
    }
  }
}

/// A sample of the space, or the goal state itself with probability goal_bias.
template <class Space, class State>
State sample_with_goal_bias(const Space& space, const Goal<State>& goal, double goal_bias, Rng& rng) {
  return uniform01(rng) < goal_bias ? goal.state : space.sample(rng);
}

/// Fills `plan` with the path from the root (node 0) to node `end` of a tree whose nodes hold
/// state, parent, incoming (estimate), edge_cost and cost; and a control, for a ControlPlan.
template <class Node, class PlanT>
void extract_path(const std::vector<Node>& tree, std::size_t end, PlanT& plan) {
  std::vector<std::size_t> chain;
  for (std::size_t i = end; i != 0; i = tree[i].parent) chain.push_back(i);
  plan.states.push_back(tree[0].state);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    if constexpr (requires { plan.controls; }) plan.controls.push_back(tree[*it].control);
    plan.states.push_back(tree[*it].state);
    plan.estimates.push_back(tree[*it].incoming);
    plan.edge_costs.push_back(tree[*it].edge_cost);
  }
  plan.cost = tree[end].cost;
  plan.solved = true;
}

/// The state `to` as reached from `from`: a space whose states carry how they were reached (the
/// heading of travel, TravelHeadingSpace) says so with `arrive(from, to)`; in others a state is
/// what it is.
template <class S>
concept ArrivalDependentSpace = requires(const S& s, const typename S::State& a) { s.arrive(a, a); };

template <class S>
typename S::State arrival(const S& space, const typename S::State& from, const typename S::State& to) {
  if constexpr (ArrivalDependentSpace<S>) {
    return space.arrive(from, to);
  } else {
    return to;
  }
}

/// A node's features, computed by the model the first time they are asked for (once per node).
template <class Node, class Model>
const auto& cached_features(Node& node, const Model& model, PlannerStats& stats) {
  if (!node.features) {
    node.features = model.features(node.state);
    ++stats.features_calls;
  }
  return *node.features;
}

/// The edges of a tree stored as in extract_path, skipping slots marked dead by `alive(node)`.
template <class Node>
auto tree_edges(const std::vector<Node>& tree) {
  std::vector<TreeEdge<decltype(Node::state)>> edges;
  for (std::size_t i = 1; i < tree.size(); ++i) {
    if constexpr (requires { tree[i].alive; }) {
      if (!tree[i].alive) continue;
    }
    edges.push_back({tree[tree[i].parent].state, tree[i].state, tree[i].incoming.success, tree[i].cost});
  }
  return edges;
}

}  // namespace lmp::detail
