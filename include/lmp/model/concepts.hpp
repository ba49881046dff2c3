// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <concepts>
#include <cstddef>
#include <span>

#include <lmp/space/concepts.hpp>

namespace lmp {

/// What a local-motion model predicts for one motion (Guzzi et al. 2020, Sec. III).
struct MotionEstimate {
  double success = 0;   ///< probability that the motion succeeds
  double duration = 0;  ///< expected duration (or another regression output, e.g. distance)
};

/// A model of local motions between states of S. `features(q1)` holds what the model needs to
/// know about the surroundings of q1 (a CNN's trunk output; empty for analytic models) and is
/// computed once per tree node; `estimate(features, q1, q2)` predicts the motion from q1 to a
/// nearby q2, once per candidate edge.
template <class M, class S>
concept LocalMotionModel = ConfigurationSpace<S> &&
    requires(const M& m, const typename S::State& q, const typename M::Features& f) {
      typename M::Features;
      { m.features(q) } -> std::same_as<typename M::Features>;
      { m.estimate(f, q, q) } -> std::same_as<MotionEstimate>;
    };

/// A model that estimates many motions from one start at once (a CNN's batched head).
template <class M, class S>
concept BatchedLocalMotionModel = LocalMotionModel<M, S> &&
    requires(const M& m, const typename S::State& q, const typename M::Features& f,
             std::span<const typename S::State> targets, std::span<MotionEstimate> out) {
      { m.estimate(f, q, targets, out) };
    };

/// Estimates of the motions from q1 to each target: batched where the model can, else one by one.
template <class M, class S>
  requires LocalMotionModel<M, S>
void estimate_all(const M& model, const typename M::Features& f, const typename S::State& q1,
                  std::span<const typename S::State> targets, std::span<MotionEstimate> out) {
  if constexpr (BatchedLocalMotionModel<M, S>) {
    model.estimate(f, q1, targets, out);
  } else {
    for (std::size_t i = 0; i < targets.size(); ++i) out[i] = model.estimate(f, q1, targets[i]);
  }
}

}  // namespace lmp
