// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include <lmp/model/concepts.hpp>

namespace lmp {

/// A goal region: states within `tolerance` of `state` in the space's metric.
template <class State>
struct Goal {
  State state;
  double tolerance = 0.3;
};

/// What a planner did, for users and benchmarks.
struct PlannerStats {
  std::size_t iterations = 0;
  std::size_t tree_size = 0;
  std::size_t features_calls = 0;       ///< model.features(q), once per expanded node
  std::size_t estimate_calls = 0;       ///< model.estimate(...), once per candidate edge
  std::size_t rejected_infeasible = 0;  ///< candidate edges with success <= tau
  double seconds = 0;                   ///< wall time of solve()
  double first_solution_seconds = std::numeric_limits<double>::quiet_NaN();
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

}  // namespace lmp
