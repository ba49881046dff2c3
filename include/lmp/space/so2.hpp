// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <concepts>
#include <numbers>

namespace lmp {

/// The angle equal to `a` modulo 2 pi, in [-pi, pi).
template <std::floating_point T>
T wrap_angle(T a) {
  constexpr T two_pi = 2 * std::numbers::pi_v<T>;
  T r = std::fmod(a + std::numbers::pi_v<T>, two_pi);
  if (r < 0) r += two_pi;
  // fmod of a value just below a multiple of 2 pi can round up to 2 pi itself.
  if (r >= two_pi) r -= two_pi;
  return r - std::numbers::pi_v<T>;
}

/// The signed shortest rotation from `a` to `b`, in [-pi, pi).
template <std::floating_point T>
T angle_difference(T a, T b) {
  return wrap_angle(b - a);
}

}  // namespace lmp
