// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <vector>

#include <lmp/terrain/simplex_noise.hpp>
#include <lmp/terrain/terrain_families.hpp>

namespace {

std::vector<float> sorted_heights(const lmp::Heightmap& map) {
  std::vector<float> v(map.heights().data(), map.heights().data() + map.heights().size());
  std::sort(v.begin(), v.end());
  return v;
}
float quantile(const std::vector<float>& sorted, double q) {
  return sorted[std::size_t(q * double(sorted.size() - 1))];
}
// Fraction of horizontal neighbour pairs whose height differs by more than `jump` metres.
double jump_fraction(const lmp::Heightmap& map, double jump) {
  const auto& h = map.heights();
  int count = 0;
  for (Eigen::Index r = 0; r < h.rows(); ++r) {
    for (Eigen::Index c = 1; c < h.cols(); ++c) count += std::abs(h(r, c) - h(r, c - 1)) > jump;
  }
  return double(count) / double(h.rows() * (h.cols() - 1));
}

// Mean |h(r, c + d) - h(r, c)|: how much the ground changes over d cells.
double mean_difference(const lmp::Heightmap& map, Eigen::Index d) {
  const auto& h = map.heights();
  return (h.rightCols(h.cols() - d) - h.leftCols(h.cols() - d)).abs().cast<double>().mean();
}
// Share of heights in [lo, hi].
double share_between(const std::vector<float>& sorted, float lo, float hi) {
  const auto n = std::upper_bound(sorted.begin(), sorted.end(), hi) - std::lower_bound(sorted.begin(), sorted.end(), lo);
  return double(n) / double(sorted.size());
}
// Share of horizontal neighbour pairs whose slope (rise over run) lies in [lo, hi].
double share_of_slopes(const lmp::Heightmap& map, double lo, double hi) {
  const auto& h = map.heights();
  const Eigen::ArrayXXd slope = (h.rightCols(h.cols() - 1) - h.leftCols(h.cols() - 1)).abs().cast<double>() / map.resolution();
  return (slope >= lo && slope <= hi).cast<double>().mean();
}

}  // namespace

TEST_CASE("simplex noise: bounded, zero-mean, continuous, seeded") {
  const lmp::SimplexNoise noise(11);
  lmp::Rng rng(1);
  double sum = 0, lo = 0, hi = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double x = lmp::uniform(rng, -100, 100), y = lmp::uniform(rng, -100, 100);
    const double v = noise(x, y);
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    // Lipschitz: a step of 1e-4 changes the value by a bounded amount.
    CHECK(std::abs(noise(x + 1e-4, y) - v) < 1e-3);
  }
  CHECK(lo >= -1.0);
  CHECK(hi <= 1.0);
  CHECK(hi - lo > 1.0);  // uses its range
  CHECK(std::abs(sum / n) < 0.05);
  CHECK(lmp::SimplexNoise(11)(3.3, 4.4) == noise(3.3, 4.4));
  CHECK(lmp::SimplexNoise(12)(3.3, 4.4) != noise(3.3, 4.4));
}

TEST_CASE("terrain families: size, range, determinism for every family") {
  for (const auto& entry : lmp::terrain_family_names) {
    const lmp::TerrainFamily family = entry.first;
    const std::string_view name = entry.second;  // clang 14 cannot capture structured bindings
    CAPTURE(name);
    const lmp::TerrainParameters p{.family = family, .size = 6, .cells = 240, .max_height = 0.4, .seed = 8};
    const lmp::Heightmap map = lmp::generate_terrain(p);
    CHECK(map.rows() == 240);
    CHECK(map.cols() == 240);
    CHECK(map.resolution() == doctest::Approx(0.025));
    CHECK(map.heights().minCoeff() == doctest::Approx(0.0));
    CHECK(map.heights().maxCoeff() == doctest::Approx(0.4));
    CHECK((map.heights() == lmp::generate_terrain(p).heights()).all());
    lmp::TerrainParameters other = p;
    other.seed = 9;
    CHECK_FALSE((map.heights() == lmp::generate_terrain(other).heights()).all());
    CHECK(lmp::terrain_family_from_string(name) == family);
  }
}

TEST_CASE("terrain families: each has its own character") {
  auto make = [](lmp::TerrainFamily f) {
    return lmp::generate_terrain({.family = f, .size = 10, .cells = 400, .max_height = 1.0, .seed = 3});
  };
  SUBCASE("bumps are smooth: no neighbour jumps above 8 cm (1 m range, 2.5 cm cells)") {
    CHECK(jump_fraction(make(lmp::TerrainFamily::bumps), 0.08) == 0.0);
  }
  SUBCASE("holes: mostly level ground at the top, with pits") {
    const auto h = sorted_heights(make(lmp::TerrainFamily::holes));
    CHECK(quantile(h, 0.5) > 0.99f);
    CHECK(quantile(h, 0.05) < 0.5f);
  }
  SUBCASE("steps: flat terraces separated by sharp edges") {
    const auto map = make(lmp::TerrainFamily::steps);
    CHECK(jump_fraction(map, 0.1) > 0.002);          // edges exist...
    CHECK(jump_fraction(map, 0.02) < 0.05);          // ...but most of the ground is flat
  }
  SUBCASE("slope with rocks: a plane explains most of the height") {
    const auto map = make(lmp::TerrainFamily::slope_rocks);
    const auto& h = map.heights();
    Eigen::MatrixXd a(h.size(), 3);
    Eigen::VectorXd b(h.size());
    for (Eigen::Index r = 0, k = 0; r < h.rows(); ++r) {
      for (Eigen::Index c = 0; c < h.cols(); ++c, ++k) {
        a.row(k) << double(c), double(r), 1.0;
        b[k] = h(r, c);
      }
    }
    const Eigen::VectorXd fit = a.colPivHouseholderQr().solve(b);
    const double residual = (a * fit - b).squaredNorm(), total = (b.array() - b.mean()).square().sum();
    CHECK(1 - residual / total > 0.5);
    CHECK(jump_fraction(map, 0.02) > 0.0);  // and rocks stand out of it
  }
  SUBCASE("rails: narrow raised lines over low ground") {
    const auto map = make(lmp::TerrainFamily::rails);
    const auto h = sorted_heights(map);
    CHECK(quantile(h, 0.75) < 0.2f);
    CHECK(quantile(h, 0.99) > 0.8f);
    CHECK(jump_fraction(map, 0.5) > 0.005);
  }
  SUBCASE("bars: mostly floor, bars of several heights") {
    const auto h = sorted_heights(make(lmp::TerrainFamily::bars));
    CHECK(quantile(h, 0.6) < 0.06f);
    CHECK(quantile(h, 0.99) > 0.3f);
  }
  SUBCASE("hills: smooth and large, no obstacles: heights 1 m apart differ by a fraction of the range") {
    const auto map = make(lmp::TerrainFamily::hills);
    CHECK(jump_fraction(map, 0.02) == 0.0);
    CHECK(mean_difference(map, 40) < 0.15);  // 40 cells = 1 m
    CHECK(mean_difference(map, 40) > 0.01);
  }
  SUBCASE("walls and curbs: mostly floor, walls at the full height, curbs a few centimetres high") {
    const auto map = make(lmp::TerrainFamily::walls);
    const auto h = sorted_heights(map);
    CHECK(quantile(h, 0.6) < 0.03f);
    CHECK(quantile(h, 0.999) > 0.95f);
    CHECK(share_between(h, 0.03f, 0.13f) > 0.005);
    CHECK(share_between(h, 0.2f, 0.9f) < 0.001);  // nothing between curbs and walls
  }
  SUBCASE("ramps: plateaus with ramps of 8-30 degrees up to them, and cliffs") {
    const auto map = make(lmp::TerrainFamily::ramps);
    CHECK(share_of_slopes(map, 0.12, 0.6) > 0.01);  // on ramps (tan 7 and 31 degrees)
    CHECK(jump_fraction(map, 0.1) > 0.0);           // the plateaus' other sides
    CHECK(quantile(sorted_heights(map), 0.25) < 0.05f);  // ground between them
  }
  SUBCASE("pits: level ground with pits, some steep and some bowls") {
    const auto map = make(lmp::TerrainFamily::pits);
    const auto h = sorted_heights(map);
    CHECK(quantile(h, 0.5) > 0.95f);
    CHECK(quantile(h, 0.02) < 0.8f);
    CHECK(jump_fraction(map, 0.1) > 0.0);
    CHECK(share_of_slopes(map, 0.1, 2.0) > 0.005);
  }
  SUBCASE("mixed: hills carrying walls, curbs, ramps and pits") {
    const auto map = make(lmp::TerrainFamily::mixed);
    const auto h = sorted_heights(map);
    CHECK(quantile(h, 0.75) - quantile(h, 0.25) > 0.05f);  // the hills
    CHECK(jump_fraction(map, 0.2) > 0.0);                   // walls and steep pits
  }
}

TEST_CASE("terrain: bad parameters raise lmp::Error") {
  CHECK_THROWS_WITH_AS(lmp::generate_terrain({.size = 0}), doctest::Contains("size"), lmp::Error);
  CHECK_THROWS_WITH_AS(lmp::generate_terrain({.size = NAN}), doctest::Contains("size"), lmp::Error);
  CHECK_THROWS_WITH_AS(lmp::generate_terrain({.cells = 1}), doctest::Contains("cells"), lmp::Error);
  CHECK_THROWS_WITH_AS(lmp::generate_terrain({.max_height = -1}), doctest::Contains("height"), lmp::Error);
  CHECK_THROWS_WITH_AS(lmp::terrain_family_from_string("dunes"), doctest::Contains("bumps, holes"), lmp::Error);
}
