// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <concepts>

#include <lmp/random.hpp>
#include <lmp/space/concepts.hpp>

namespace lmp {

/// A system moved by controls held constant for a fixed duration (the local motions of
/// control-based planners such as Sst): `space()` holds its states, `sample_control` draws a
/// control, `propagate(q, u)` is the state after `duration()` seconds of u from q.
template <class Sys>
concept ControlSystem = requires(const Sys& sys, const typename Sys::State& q, const typename Sys::Control& u,
                                 Rng& rng) {
  typename Sys::Space;
  requires ConfigurationSpace<typename Sys::Space>;
  requires std::same_as<typename Sys::State, typename Sys::Space::State>;
  typename Sys::Control;
  { sys.space() } -> std::convertible_to<const typename Sys::Space&>;
  { sys.sample_control(rng) } -> std::same_as<typename Sys::Control>;
  { sys.propagate(q, u) } -> std::same_as<typename Sys::State>;
  { sys.duration() } -> std::convertible_to<double>;
};

}  // namespace lmp
