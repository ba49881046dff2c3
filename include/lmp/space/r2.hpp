// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <concepts>
#include <utility>

#include <lmp/random.hpp>
#include <lmp/space/bounds.hpp>

namespace lmp {

/// The plane inside a bounding box, with the Euclidean metric. Used for the rover setup, whose
/// plans keep the start heading (paper Sec. V-A).
template <std::floating_point T = double>
class R2Space {
 public:
  using Scalar = T;
  using State = Eigen::Matrix<T, 2, 1>;
  static constexpr int dimension = 2;
  static constexpr int embedding_dimension = 2;
  /// The embedding is the state itself: Euclidean distances in it are the space's distances.
  static constexpr bool embedding_is_isometric = true;

  explicit R2Space(Box<T, 2> bounds) : bounds_(std::move(bounds)) {}

  [[nodiscard]] const Box<T, 2>& bounds() const noexcept { return bounds_; }

  [[nodiscard]] T distance(const State& a, const State& b) const { return (b - a).norm(); }

  [[nodiscard]] State interpolate(const State& a, const State& b, T t) const {
    return a + t * (b - a);
  }

  [[nodiscard]] State steer(const State& from, const State& to, T max_length) const {
    const T d = distance(from, to);
    return d <= max_length ? to : interpolate(from, to, max_length / d);
  }

  [[nodiscard]] State sample(Rng& rng) const {
    State s;
    for (int i = 0; i < 2; ++i) {
      s[i] = static_cast<T>(uniform(rng, bounds_.lower()[i], bounds_.upper()[i]));
    }
    return s;
  }

  [[nodiscard]] bool contains(const State& s) const { return bounds_.contains(s); }

  [[nodiscard]] Eigen::Matrix<T, 2, 1> embed(const State& s) const { return s; }

 private:
  Box<T, 2> bounds_;
};

}  // namespace lmp
