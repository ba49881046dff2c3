// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <concepts>
#include <utility>
#include <numbers>
#include <string>

#include <lmp/error.hpp>
#include <lmp/random.hpp>
#include <lmp/space/bounds.hpp>
#include <lmp/space/so2.hpp>

namespace lmp {

/// A planar pose: position in metres, heading in radians (counter-clockwise from +x).
template <std::floating_point T = double>
struct Pose2 {
  T x{};
  T y{};
  T theta{};

  [[nodiscard]] Eigen::Matrix<T, 2, 1> position() const { return {x, y}; }
  friend bool operator==(const Pose2&, const Pose2&) = default;
};

/// Poses in a bounding box: R^2 x SO(2), for the differential-drive setup.
///
/// distance(a, b) = sqrt(|p_b - p_a|^2 + (w |theta_b - theta_a|)^2) with the shortest angle and
/// heading weight w (metres per radian): the L2 product of the Euclidean and the arc metric, so
/// a metric. The embedding (x, y, w cos theta, w sin theta) measures the chord instead of the
/// arc, which is never longer: kd-tree radius queries on it return a superset.
template <std::floating_point T = double>
class Se2Space {
 public:
  using Scalar = T;
  using State = Pose2<T>;
  static constexpr int dimension = 3;
  static constexpr int embedding_dimension = 4;

  /// \throws lmp::Error unless heading_weight is finite and positive.
  explicit Se2Space(Box<T, 2> bounds, T heading_weight = T{1})
      : bounds_(std::move(bounds)), heading_weight_(heading_weight) {
    if (!std::isfinite(heading_weight) || !(heading_weight > 0)) {
      throw Error("Se2Space: heading weight must be finite and positive, got " +
                  std::to_string(heading_weight));
    }
  }

  [[nodiscard]] const Box<T, 2>& bounds() const noexcept { return bounds_; }
  [[nodiscard]] T heading_weight() const noexcept { return heading_weight_; }

  [[nodiscard]] T distance(const State& a, const State& b) const {
    const T dx = b.x - a.x;
    const T dy = b.y - a.y;
    const T dtheta = heading_weight_ * angle_difference(a.theta, b.theta);
    return std::sqrt(dx * dx + dy * dy + dtheta * dtheta);
  }

  /// Straight segment for the position, shortest rotation for the heading.
  [[nodiscard]] State interpolate(const State& a, const State& b, T t) const {
    return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y),
            wrap_angle(a.theta + t * angle_difference(a.theta, b.theta))};
  }

  [[nodiscard]] State steer(const State& from, const State& to, T max_length) const {
    const T d = distance(from, to);
    return d <= max_length ? to : interpolate(from, to, max_length / d);
  }

  /// Uniform position in the box, uniform heading in [-pi, pi).
  [[nodiscard]] State sample(Rng& rng) const {
    const auto& lo = bounds_.lower();
    const auto& hi = bounds_.upper();
    return {static_cast<T>(uniform(rng, lo.x(), hi.x())),
            static_cast<T>(uniform(rng, lo.y(), hi.y())),
            static_cast<T>(uniform(rng, -std::numbers::pi, std::numbers::pi))};
  }

  [[nodiscard]] bool contains(const State& s) const {
    return bounds_.contains(s.position()) && std::isfinite(s.theta);
  }

  [[nodiscard]] Eigen::Matrix<T, 4, 1> embed(const State& s) const {
    return {s.x, s.y, heading_weight_ * std::cos(s.theta), heading_weight_ * std::sin(s.theta)};
  }

 private:
  Box<T, 2> bounds_;
  T heading_weight_;
};

}  // namespace lmp
