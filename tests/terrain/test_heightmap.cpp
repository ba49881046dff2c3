// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <cmath>

#include <lmp/random.hpp>
#include <lmp/terrain/heightmap.hpp>

namespace {
// An asymmetric plane: bilinear interpolation reproduces it exactly between cell centres.
double plane(double x, double y) { return 0.3 * x - 0.7 * y + 2.0; }

lmp::Heightmap plane_map(double resolution, Eigen::Vector2d origin, int rows, int cols) {
  lmp::HeightArray h(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      h(r, c) = static_cast<float>(plane(origin.x() + (c + 0.5) * resolution, origin.y() + (r + 0.5) * resolution));
    }
  }
  return lmp::Heightmap(h, resolution, origin);
}
}  // namespace

TEST_CASE("heightmap: cell centres follow DESIGN.md, row 0 is the smallest y") {
  const lmp::Heightmap map = plane_map(0.1, {-1.0, 2.0}, 7, 5);
  CHECK(map.cell_centre(0, 0).x() == doctest::Approx(-0.95));
  CHECK(map.cell_centre(0, 0).y() == doctest::Approx(2.05));
  CHECK(map.cell_centre(6, 4).x() == doctest::Approx(-0.55));
  CHECK(map.cell_centre(6, 4).y() == doctest::Approx(2.65));
  CHECK(map.extent().x() == doctest::Approx(0.5));
  CHECK(map.extent().y() == doctest::Approx(0.7));
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 5; ++c) {
      const auto p = map.cell_centre(r, c);
      CHECK(map.height_at(p.x(), p.y()) == doctest::Approx(map.heights()(r, c)));
    }
  }
  CHECK(map.contains(-1.0, 2.0));
  CHECK(map.contains(-0.5, 2.699));
  CHECK_FALSE(map.contains(-1.01, 2.3));
  CHECK_FALSE(map.contains(-0.7, 2.71));
}

TEST_CASE("heightmap: bilinear between centres, clamped outside them") {
  const lmp::Heightmap map = plane_map(0.25, {0.5, -1.0}, 9, 13);
  lmp::Rng rng(3);
  for (int k = 0; k < 1000; ++k) {
    // Inside the hull of the cell centres the plane is reproduced exactly.
    const double x = lmp::uniform(rng, 0.5 + 0.125, 0.5 + 13 * 0.25 - 0.125);
    const double y = lmp::uniform(rng, -1.0 + 0.125, -1.0 + 9 * 0.25 - 0.125);
    CAPTURE(x);
    CAPTURE(y);
    CHECK(map.height_at(x, y) == doctest::Approx(plane(x, y)).epsilon(1e-5));
  }
  // Far outside: the nearest border cell centre's value.
  CHECK(map.height_at(-100, -100) == doctest::Approx(map.heights()(0, 0)));
  CHECK(map.height_at(100, 100) == doctest::Approx(map.heights()(8, 12)));
  CHECK(map.height_at(100, 0.2) == doctest::Approx(plane(0.5 + 12.5 * 0.25, 0.2)).epsilon(1e-5));
  // Non-finite coordinates are clamped as well, never undefined behaviour.
  CHECK(std::isfinite(map.height_at(NAN, 0.2)));
  CHECK(std::isfinite(map.height_at(INFINITY, -INFINITY)));
}

TEST_CASE("heightmap: a single cell is a constant map") {
  lmp::HeightArray h(1, 1);
  h(0, 0) = 0.25f;
  const lmp::Heightmap map(h, 1.0);
  CHECK(map.height_at(-5, 7) == 0.25f);
  CHECK(map.height_at(0.5, 0.5) == 0.25f);
}

TEST_CASE("heightmap: bad input raises lmp::Error naming the problem") {
  CHECK_THROWS_WITH_AS(lmp::Heightmap(lmp::HeightArray(0, 4), 0.1), doctest::Contains("zero-sized"), lmp::Error);
  const lmp::HeightArray ok = lmp::HeightArray::Zero(3, 4);
  CHECK_THROWS_WITH_AS(lmp::Heightmap(ok, 0.0), doctest::Contains("resolution"), lmp::Error);
  CHECK_THROWS_WITH_AS(lmp::Heightmap(ok, -0.1), doctest::Contains("resolution"), lmp::Error);
  CHECK_THROWS_WITH_AS(lmp::Heightmap(ok, NAN), doctest::Contains("resolution"), lmp::Error);
  CHECK_THROWS_WITH_AS(lmp::Heightmap(ok, 0.1, {NAN, 0}), doctest::Contains("origin"), lmp::Error);
  lmp::HeightArray bad = ok;
  bad(2, 1) = NAN;
  CHECK_THROWS_WITH_AS(lmp::Heightmap(bad, 0.1), doctest::Contains("row 2, column 1"), lmp::Error);
  bad(2, 1) = -INFINITY;
  CHECK_THROWS_WITH_AS(lmp::Heightmap(bad, 0.1), doctest::Contains("finite"), lmp::Error);
}
