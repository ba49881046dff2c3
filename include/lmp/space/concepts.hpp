// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <concepts>

#include <lmp/random.hpp>

namespace lmp {

/// A configuration space: states with a metric, steering and uniform sampling; what every
/// planner asks of its space.
///
/// - `distance` is a metric (zero on equal states, symmetric, triangle inequality).
/// - `steer(from, to, length)` is `to` if it is at most `length` away, otherwise the state on the
///   way at exactly `length`.
/// - `dimension` is the space's dimension (RRT*'s shrinking radius depends on it).
template <class S>
concept ConfigurationSpace =
    requires(const S& s, const typename S::State& a, typename S::Scalar t, Rng& rng) {
      requires std::floating_point<typename S::Scalar>;
      { S::dimension } -> std::convertible_to<int>;
      { s.distance(a, a) } -> std::same_as<typename S::Scalar>;
      { s.steer(a, a, t) } -> std::same_as<typename S::State>;
      { s.sample(rng) } -> std::same_as<typename S::State>;
      { s.contains(a) } -> std::same_as<bool>;
    };

/// A space whose states a kd-tree can index (KdTreeIndex): `embed` maps a state into
/// R^embedding_dimension such that the Euclidean distance of embeddings never exceeds
/// `distance` (so radius queries on embeddings return a superset of the true neighbours).
template <class S>
concept EmbeddedSpace = ConfigurationSpace<S> && requires(const S& s, const typename S::State& a) {
  { S::embedding_dimension } -> std::convertible_to<int>;
  { s.embed(a) } -> std::same_as<Eigen::Matrix<typename S::Scalar, S::embedding_dimension, 1>>;
};

/// A space with geodesics: `interpolate(a, b, t)` walks the shortest path from a (t = 0) to b
/// (t = 1), and distance(a, interpolate(a, b, t)) = t distance(a, b). No planner needs it; the
/// spaces lmp ships have it, for users who check or draw motions.
template <class S>
concept InterpolatingSpace = ConfigurationSpace<S> && requires(const S& s, const typename S::State& a, typename S::Scalar t) {
  { s.interpolate(a, a, t) } -> std::same_as<typename S::State>;
};

/// Whether Euclidean distances between embeddings equal the space's distances (a space says so
/// with `static constexpr bool embedding_is_isometric = true`); else they only bound them from
/// below, and nearest-neighbour indices refine their candidates with the space's metric.
template <class S>
constexpr bool isometric_embedding() {
  if constexpr (requires { S::embedding_is_isometric; }) {
    return S::embedding_is_isometric;
  } else {
    return false;
  }
}

}  // namespace lmp
