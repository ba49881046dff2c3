// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <concepts>
#include <utility>

#include <lmp/random.hpp>
#include <lmp/space/bounds.hpp>
#include <lmp/space/se2.hpp>

namespace lmp {

/// Poses of a robot that turns towards each waypoint and then drives straight to it (the SE(2)
/// rover): a state is a position and the heading the robot arrives there with, which is the
/// direction of travel from the state it came from. Planners choose positions; `arrive(from, to)`
/// gives the heading. The metric is the Euclidean distance of the positions (turning in place is
/// part of every motion, so headings cost nothing by themselves).
template <std::floating_point T = double>
class TravelHeadingSpace {
 public:
  using Scalar = T;
  using State = Pose2<T>;
  static constexpr int dimension = 2;
  static constexpr int embedding_dimension = 2;
  static constexpr bool embedding_is_isometric = true;

  explicit TravelHeadingSpace(Box<T, 2> bounds) : bounds_(std::move(bounds)) {}

  [[nodiscard]] const Box<T, 2>& bounds() const noexcept { return bounds_; }

  [[nodiscard]] T distance(const State& a, const State& b) const { return (b.position() - a.position()).norm(); }

  /// `to`'s position, with the heading of travel from `from` (`from`'s own if they coincide).
  [[nodiscard]] State arrive(const State& from, const State& to) const {
    const Eigen::Matrix<T, 2, 1> d = to.position() - from.position();
    return {to.x, to.y, d.squaredNorm() > 0 ? std::atan2(d.y(), d.x()) : from.theta};
  }

  [[nodiscard]] State interpolate(const State& a, const State& b, T t) const {
    const Eigen::Matrix<T, 2, 1> p = a.position() + t * (b.position() - a.position());
    return arrive(a, {p.x(), p.y(), 0});
  }

  [[nodiscard]] State steer(const State& from, const State& to, T max_length) const {
    const T d = distance(from, to);
    return d <= max_length ? arrive(from, to) : interpolate(from, to, max_length / d);
  }

  /// A random position (its heading is decided by the state it is reached from).
  [[nodiscard]] State sample(Rng& rng) const {
    return {static_cast<T>(uniform(rng, bounds_.lower()[0], bounds_.upper()[0])),
            static_cast<T>(uniform(rng, bounds_.lower()[1], bounds_.upper()[1])), T(0)};
  }

  [[nodiscard]] bool contains(const State& s) const { return bounds_.contains(s.position()) && std::isfinite(s.theta); }

  [[nodiscard]] Eigen::Matrix<T, 2, 1> embed(const State& s) const { return s.position(); }

 private:
  Box<T, 2> bounds_;
};

}  // namespace lmp
