// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <string>
#include <utility>

#include <lmp/error.hpp>
#include <lmp/random.hpp>
#include <lmp/space/se2.hpp>

namespace lmp {

/// A differential drive's control: forward speed (m/s) and turn rate (rad/s, counter-clockwise).
struct Twist {
  double v = 0;
  double omega = 0;
  friend bool operator==(const Twist&, const Twist&) = default;
};

/// The bounds of a unicycle's controls: v is +-speed (or +speed only), omega uniform in
/// [-max_turn_rate, max_turn_rate], each held for `duration` seconds. Defaults: the paper's
/// Mighty Thymio motions (8 cm/s forward or backward, 0.5 rad/s, 1 s).
struct UnicycleLimits {
  double speed = 0.08;
  bool forward_only = false;
  double max_turn_rate = 0.5;
  double duration = 1.0;
};

/// The pose after moving from q along the exact unicycle arc of u for t seconds:
///   theta(t) = theta + omega t,
///   x(t) = x + v/omega (sin theta(t) - sin theta),  y(t) = y - v/omega (cos theta(t) - cos theta),
/// and the straight line for omega -> 0 (written in a form without cancellation near 0).
inline Pose2<double> unicycle_arc(const Pose2<double>& q, const Twist& u, double t) {
  const double turn = u.omega * t;
  // v/omega (sin(a + turn) - sin a) = v t sinc(turn/2) cos(a + turn/2), and likewise for y.
  const double half = 0.5 * turn;
  const double sinc = std::abs(half) < 1e-6 ? 1 - half * half / 6 : std::sin(half) / half;
  const double chord = u.v * t * sinc;
  return {q.x + chord * std::cos(q.theta + half), q.y + chord * std::sin(q.theta + half),
          wrap_angle(q.theta + turn)};
}

/// A differential-drive robot on SE(2), moved by exact unicycle arcs (a ControlSystem).
class UnicycleSystem {
 public:
  using Space = Se2Space<double>;
  using State = Pose2<double>;
  using Control = Twist;

  /// \throws lmp::Error for non-finite or non-positive limits.
  explicit UnicycleSystem(Space space, UnicycleLimits limits = {}) : space_(std::move(space)), limits_(limits) {
    const auto check = [](double value, const char* what) {
      if (!std::isfinite(value) || !(value > 0)) {
        throw Error(std::string("UnicycleSystem: ") + what + " must be finite and positive, got " + std::to_string(value));
      }
    };
    check(limits.speed, "speed");
    check(limits.max_turn_rate, "max turn rate");
    check(limits.duration, "duration");
  }

  [[nodiscard]] const Space& space() const { return space_; }
  [[nodiscard]] const UnicycleLimits& limits() const { return limits_; }
  [[nodiscard]] double duration() const { return limits_.duration; }

  /// v = +-speed with equal chances (or +speed), omega uniform in [-max, max].
  [[nodiscard]] Control sample_control(Rng& rng) const {
    const bool backward = !limits_.forward_only && uniform01(rng) < 0.5;
    return {backward ? -limits_.speed : limits_.speed, uniform(rng, -limits_.max_turn_rate, limits_.max_turn_rate)};
  }

  [[nodiscard]] bool admissible(const Control& u) const {
    const bool speed_ok = u.v == limits_.speed || (!limits_.forward_only && u.v == -limits_.speed);
    return speed_ok && std::abs(u.omega) <= limits_.max_turn_rate;
  }

  [[nodiscard]] State propagate(const State& q, const Control& u) const { return unicycle_arc(q, u, limits_.duration); }

 private:
  Space space_;
  UnicycleLimits limits_;
};

}  // namespace lmp
