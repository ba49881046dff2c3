// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <lmp/model/concepts.hpp>
#include <lmp/space/so2.hpp>

namespace lmp {

/// A goal region: states within `tolerance` of `state` in the space's metric; for poses
/// (PoseState), the position within `tolerance` metres and, if `heading_tolerance` is finite,
/// the heading within that many radians (the default ignores the heading).
template <class State>
struct Goal {
  State state;
  double tolerance = 0.3;
  double heading_tolerance = std::numeric_limits<double>::infinity();
};

/// A state with a position and a heading, such as Pose2 or a user's own pose type: goals on
/// such states compare positions and headings apart.
template <class State>
concept PoseState = requires(const State& q) {
  { (q.position() - q.position()).norm() } -> std::convertible_to<double>;
  { q.theta } -> std::convertible_to<double>;
};

/// Whether q lies in the goal region.
template <class Space, class State>
bool reaches(const Space& space, const Goal<State>& goal, const State& q) {
  if constexpr (PoseState<State>) {
    return double((q.position() - goal.state.position()).norm()) <= goal.tolerance &&
           std::abs(angle_difference(double(q.theta), double(goal.state.theta))) <= goal.heading_tolerance;
  } else {
    return space.distance(q, goal.state) <= goal.tolerance;
  }
}

/// One point of the anytime trace: the best solution's cost after `iteration` iterations.
struct CostPoint {
  std::size_t iteration;
  double seconds;
  double cost;
};

/// What a planner did, for users and benchmarks.
struct PlannerStats {
  std::size_t iterations = 0;
  std::size_t tree_size = 0;
  std::size_t features_calls = 0;       ///< model.features(q), once per expanded node
  std::size_t estimate_calls = 0;       ///< model.estimate(...), once per candidate edge
  std::size_t rejected_infeasible = 0;  ///< candidate edges with success <= tau
  std::size_t rejected_out_of_range = 0;  ///< candidates outside the model's range or the space
  std::size_t pruned = 0;                 ///< nodes removed again (Sst's dominated leaves)
  std::size_t rewires = 0;           ///< RrtStar: nodes moved under a cheaper parent
  std::size_t rewires_with_children = 0;  ///< of them, arrival-dependent nodes whose children were re-estimated
  std::size_t rejected_rewires = 0;  ///< RrtStar: cheaper parents refused since a child would lose (arrival-dependent states)
  double seconds = 0;                   ///< wall time of solve()
  double first_solution_seconds = std::numeric_limits<double>::quiet_NaN();
  std::vector<CostPoint> cost_trace;  ///< every improvement of the best solution's cost
};

/// A path of local motions: states[0] is the start; edge i goes from states[i] to states[i+1].
template <class State>
struct Plan {
  bool solved = false;
  std::vector<State> states;
  std::vector<MotionEstimate> estimates;  ///< per edge
  std::vector<double> edge_costs;         ///< per edge
  double cost = std::numeric_limits<double>::infinity();
  PlannerStats stats;

  /// The product of the edges' success probabilities (edges assumed independent, Eq. 1).
  [[nodiscard]] double success_probability() const {
    double p = 1;
    for (const auto& e : estimates) p *= e.success;
    return p;
  }
  /// The sum of the edges' expected durations.
  [[nodiscard]] double expected_duration() const {
    double t = 0;
    for (const auto& e : estimates) t += e.duration;
    return t;
  }
};

/// A plan of a control-based planner: controls[i] drives states[i] to states[i+1].
template <class State, class Control>
struct ControlPlan : Plan<State> {
  std::vector<Control> controls;
};

/// One edge of a planner's tree, for pictures.
template <class State>
struct TreeEdge {
  State from;
  State to;
  double success;
  double cost = 0;  ///< of the tree's path from its root to `to`
};

}  // namespace lmp
