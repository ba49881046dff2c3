// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <concepts>
#include <cstddef>
#include <vector>

#include <lmp/space/concepts.hpp>

namespace lmp {

/// An index of states, numbered in insertion order, answering exact nearest and radius queries
/// under the space's own distance, and handing back the state of a number. Ties go to the smallest number, so every index agrees with
/// the brute-force LinearIndex exactly.
template <class N, class S>
concept NearestIndex = ConfigurationSpace<S> &&
    requires(N& n, const N& cn, const typename S::State& q, typename S::Scalar r, std::vector<std::size_t>& out) {
      { n.add(q) } -> std::same_as<std::size_t>;
      { cn.size() } -> std::same_as<std::size_t>;
      { cn.nearest(q) } -> std::same_as<std::size_t>;
      { cn.within(q, r, out) };
      { cn.state(std::size_t{}) } -> std::convertible_to<const typename S::State&>;
    };

/// An index whose states can be taken out again (Sst's active set).
template <class N, class S>
concept RemovableNearestIndex = NearestIndex<N, S> && requires(N& n, const N& cn, std::size_t i) {
  { n.remove(i) };
  { cn.live() } -> std::same_as<std::size_t>;
};

}  // namespace lmp
