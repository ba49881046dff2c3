// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>

#include <lmp/model/concepts.hpp>

namespace lmp {

/// An additive, non-negative edge cost from a motion's estimate and its length in the space.
template <class C>
concept EdgeCost = requires(const C& c, const MotionEstimate& e, double length) {
  { c(e, length) } -> std::convertible_to<double>;
};

/// -log p: summed over a path, minus the log of its success probability if edges are
/// independent (Guzzi et al. 2020, Eq. 1). Infinite for p = 0.
struct SurvivalRisk {
  double operator()(const MotionEstimate& e, double) const {
    return e.success > 0 ? -std::log(std::min(e.success, 1.0)) : std::numeric_limits<double>::infinity();
  }
};

/// The expected duration of the motion.
struct ExpectedDuration {
  double operator()(const MotionEstimate& e, double) const { return e.duration; }
};

/// The motion's length in the space's metric.
struct PathLength {
  double operator()(const MotionEstimate&, double length) const { return length; }
};

/// One per edge (the paper's cost for the differential drive's SST).
struct EdgeCount {
  double operator()(const MotionEstimate&, double) const { return 1; }
};

/// Survival risk plus `per_second` per predicted second: a path's cost trades its risk against
/// its predicted duration. Negative or NaN durations count 0 (a regression's output is not
/// bounded), so the cost stays non-negative; with per_second = 0 it is the survival risk exactly.
struct RiskAndDuration {
  /// The largest sensible price: far past any use (-log p would no longer count), and small
  /// enough that a path's sum of costs stays finite.
  static constexpr double max_per_second = 1e6;
  double per_second = 0;
  double operator()(const MotionEstimate& e, double length) const {
    const double risk = SurvivalRisk{}(e, length);
    return per_second > 0 ? risk + per_second * (e.duration > 0 ? e.duration : 0.0) : risk;
  }
};

/// a A + b B for two edge costs, e.g. risk plus a duration penalty.
template <EdgeCost A, EdgeCost B>
struct WeightedSum {
  double weight_a = 1;
  A a{};
  double weight_b = 1;
  B b{};
  double operator()(const MotionEstimate& e, double length) const {
    return weight_a * a(e, length) + weight_b * b(e, length);
  }
};

}  // namespace lmp
