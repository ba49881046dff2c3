// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include <lmp/space/so2.hpp>

TEST_CASE("wrap_angle lands in [-pi, pi) and keeps the angle modulo 2 pi") {
  const double pi = std::numbers::pi;
  for (double a = -50; a <= 50; a += 0.0137) {
    CAPTURE(a);
    const double w = lmp::wrap_angle(a);
    CHECK(w >= -pi);
    CHECK(w < pi);
    CHECK(std::cos(w) == doctest::Approx(std::cos(a)));
    CHECK(std::sin(w) == doctest::Approx(std::sin(a)));
  }
  CHECK(lmp::wrap_angle(pi) == doctest::Approx(-pi));
  CHECK(lmp::wrap_angle(-pi) == doctest::Approx(-pi));
  CHECK(lmp::wrap_angle(std::nextafter(pi, 0.0)) < pi);
}

TEST_CASE("angle_difference is the signed shortest rotation") {
  const double pi = std::numbers::pi;
  CHECK(lmp::angle_difference(0.1, 0.3) == doctest::Approx(0.2));
  CHECK(lmp::angle_difference(0.3, 0.1) == doctest::Approx(-0.2));
  CHECK(lmp::angle_difference(pi - 0.1, -pi + 0.1) == doctest::Approx(0.2));
  CHECK(lmp::angle_difference(-pi + 0.1, pi - 0.1) == doctest::Approx(-0.2));
}
