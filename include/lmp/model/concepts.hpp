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

/// A model of motions, each described by a `Motion` (a target state, or a control), from a
/// start state. `features(q1)` holds what the model needs to know about the surroundings of q1
/// (a CNN's trunk output; empty for analytic models) and is computed once per tree node;
/// `estimate(features, q1, motion)` predicts one motion, once per candidate edge.
template <class M, class State, class Motion>
concept MotionModel = requires(const M& m, const State& q, const typename M::Features& f, const Motion& u) {
  typename M::Features;
  { m.features(q) } -> std::same_as<typename M::Features>;
  { m.estimate(f, q, u) } -> std::same_as<MotionEstimate>;
};

/// A model of local motions from q1 to a nearby state q2 of S (the geometric planners' model).
template <class M, class S>
concept LocalMotionModel = ConfigurationSpace<S> && MotionModel<M, typename S::State, typename S::State>;

/// A model that estimates many motions from one start at once (a CNN's batched head).
template <class M, class State, class Motion>
concept BatchedMotionModel = MotionModel<M, State, Motion> &&
    requires(const M& m, const State& q, const typename M::Features& f, std::span<const Motion> motions,
             std::span<MotionEstimate> out) {
      { m.estimate(f, q, motions, out) };
    };

/// A model that can tell, before any estimate, that a motion is outside what it was trained
/// on (the rover's 0.15-0.5 m rule): planners then skip the estimate and count the rejection.
template <class M, class State, class Motion>
concept RangeLimitedModel = MotionModel<M, State, Motion> && requires(const M& m, const State& q, const Motion& u) {
  { m.in_range(q, u) } -> std::convertible_to<bool>;
};

/// Whether `model` accepts the motion at all: true for models without a range rule.
template <class M, class State, class Motion>
  requires MotionModel<M, State, Motion>
bool in_range(const M& model, const State& q, const Motion& u) {
  if constexpr (RangeLimitedModel<M, State, Motion>) {
    return model.in_range(q, u);
  } else {
    return true;
  }
}

/// Estimates of the motions from q1: batched where the model can, else one by one.
template <class M, class State, class Motion>
  requires MotionModel<M, State, Motion>
void estimate_all(const M& model, const typename M::Features& f, const State& q1, std::span<const Motion> motions,
                  std::span<MotionEstimate> out) {
  if constexpr (BatchedMotionModel<M, State, Motion>) {
    model.estimate(f, q1, motions, out);
  } else {
    for (std::size_t i = 0; i < motions.size(); ++i) out[i] = model.estimate(f, q1, motions[i]);
  }
}

}  // namespace lmp
