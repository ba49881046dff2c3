// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Robot-centred patches against oracles that share no code with lmp: an analytic plane, an
// independent brute-force formula, and where a landmark must appear for each heading.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <lmp/random.hpp>
#include <lmp/terrain/patch.hpp>

#include "fixtures/patch_oracle.hpp"

namespace {

constexpr double pi = std::numbers::pi;
const double headings[] = {0, pi / 2, pi, 3 * pi / 2, 0.3, -2.2, 4.0};

using lmp::test::brute_height;
using lmp::test::pixel_world;

lmp::HeightArray random_array(int rows, int cols, std::uint64_t seed) {
  lmp::Rng rng(seed);
  lmp::HeightArray h(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) h(r, c) = static_cast<float>(lmp::uniform(rng, 0, 1));
  }
  return h;
}

}  // namespace

TEST_CASE("patch: a plane is reproduced exactly at every heading") {
  const double res = 0.05;
  const Eigen::Vector2d origin(-2.0, 1.0);
  lmp::HeightArray h(200, 200);
  auto plane = [](Eigen::Vector2d p) { return 0.3 * p.x() - 0.7 * p.y() + 2.0; };
  for (int r = 0; r < 200; ++r) {
    for (int c = 0; c < 200; ++c) h(r, c) = float(plane(origin + res * Eigen::Vector2d(c + 0.5, r + 0.5)));
  }
  const lmp::Heightmap map(h, res, origin);
  const Eigen::Vector2d centre(3.0, 5.5);
  constexpr int size = 16;
  for (const bool subtract : {false, true}) {
    for (const double heading : headings) {
      CAPTURE(heading);
      CAPTURE(subtract);
      const auto patch = lmp::extract_patch<size>(map, centre, heading, {.resolution = 0.03, .subtract_centre_height = subtract});
      for (int i = 0; i < size; ++i) {
        for (int j = 0; j < size; ++j) {
          const double expected = plane(pixel_world(centre, heading, size, 0.03, i, j)) - (subtract ? plane(centre) : 0.0);
          CHECK(patch(i, j) == doctest::Approx(expected).epsilon(1e-5).scale(1.0));
        }
      }
      if (subtract) CHECK(std::abs(patch(size / 2 - 1, size / 2)) < 1e-5);
    }
  }
}

TEST_CASE("patch: equals an independent brute-force formula, also across the map border") {
  const double res = 0.1;
  const Eigen::Vector2d origin(0.5, -0.25);
  const lmp::HeightArray h = random_array(37, 53, 99);  // asymmetric: rows != cols
  const lmp::Heightmap map(h, res, origin);
  lmp::Rng rng(5);
  constexpr int size = 20;
  for (int trial = 0; trial < 40; ++trial) {
    // Centres inside and outside the map, so that clamping is exercised.
    const Eigen::Vector2d centre(lmp::uniform(rng, -0.5, 6.5), lmp::uniform(rng, -1.0, 4.5));
    const double heading = trial < 7 ? headings[trial] : lmp::uniform(rng, -10, 10);
    const double patch_res = lmp::uniform(rng, 0.02, 0.2);
    CAPTURE(trial);
    const auto patch = lmp::extract_patch<size>(map, centre, heading, {.resolution = patch_res});
    for (int i = 0; i < size; ++i) {
      for (int j = 0; j < size; ++j) {
        const double expected = brute_height(h, res, origin, pixel_world(centre, heading, size, patch_res, i, j));
        CHECK(patch(i, j) == doctest::Approx(expected).epsilon(1e-5).scale(1.0));
      }
    }
  }
}

namespace {

// The fastest kernel against the scalar reference, on poses whose patches lie inside the map
// (the vector paths) and across its border (blocks wholly inside, the clamped scalar path for
// the rest), on random heights in cells of 2 cm, so that a wrong cell or weight shows.
template <int Size>
void check_fastest_against_scalar(const lmp::Heightmap& map, lmp::Rng& rng, double min_res, double max_res) {
  const Eigen::Vector2d lo = map.origin(), hi = map.origin() + map.extent();
  int inside = 0;  // patches wholly on the map, which the vector path samples
  for (int trial = 0; trial < 60; ++trial) {
    const double heading = lmp::uniform(rng, -4, 4), res = lmp::uniform(rng, min_res, max_res);
    // Two in three patches drawn wholly on the map where they fit, the others anywhere.
    const double margin = trial % 3 != 0 ? 0.75 * Size * res : -0.3;
    const bool fits = 2 * margin < std::min(map.extent().x(), map.extent().y());
    inside += trial % 3 != 0 && fits;  // 0.75 Size res from the edges: past the half-diagonal
    const Eigen::Vector2d centre(lmp::uniform(rng, lo.x() + (fits ? margin : -0.3), hi.x() - (fits ? margin : -0.3)),
                                 lmp::uniform(rng, lo.y() + (fits ? margin : -0.3), hi.y() - (fits ? margin : -0.3)));
    const lmp::PatchGeometry geometry{.resolution = res, .subtract_centre_height = trial % 2 == 0};
    CAPTURE(Size);
    CAPTURE(trial);
    const auto fast = lmp::extract_patch<Size>(map, centre, heading, geometry);
    const auto scalar = lmp::extract_patch<Size>(map, centre, heading, geometry, lmp::PatchKernel::scalar);
    // Bit for bit: all round every step alike (the tests build without FMA contraction).
    CHECK((fast.array() == scalar.array()).all());
    const auto oracle = lmp::test::oracle_patch(map, centre, heading, Size, res, geometry.subtract_centre_height);
    double worst = 0;
    for (int k = 0; k < Size * Size; ++k) worst = std::max(worst, std::abs(double(fast.data()[k]) - oracle[std::size_t(k)]));
    CHECK(worst <= 1e-5 * (1 + map.heights().abs().maxCoeff()));  // float heights: relative to their size
  }
  CHECK(inside >= 20);
}

}  // namespace

TEST_CASE("patch: the fastest kernel (AVX-512 where the CPU has it) equals the scalar reference") {
  const std::string kernel = lmp::detail::cpu_has_avx512() ? "used" : "not available, both kernels are scalar";
  MESSAGE("AVX-512 patch kernels: " << kernel);
  const lmp::Heightmap map(random_array(250, 190, 7), 0.02, {-1.0, 2.0});
  lmp::Rng rng(11);
  // Patches up to 1.4 map cells per pixel: blocks of 4 x 4, the rest by rows.
  check_fastest_against_scalar<100>(map, rng, 0.005, 0.028);
  check_fastest_against_scalar<80>(map, rng, 0.005, 0.028);
  check_fastest_against_scalar<13>(map, rng, 0.005, 0.028);  // 3 x 3 blocks, a row and a column by rows
  check_fastest_against_scalar<5>(map, rng, 0.005, 0.028);   // 1 block, a row and a column by rows
  check_fastest_against_scalar<3>(map, rng, 0.005, 0.028);   // no block
  // Far from zero, where a float's steps are coarse, and on maps of 8 cells and fewer.
  const lmp::Heightmap high(lmp::HeightArray(1000 + 50 * random_array(250, 190, 9)), 0.02, {0.0, 0.0});
  check_fastest_against_scalar<100>(high, rng, 0.005, 0.028);
  for (const auto& [rows, cols] : {std::pair{8, 8}, std::pair{8, 40}, std::pair{40, 8}, std::pair{7, 30}}) {
    const lmp::Heightmap small(random_array(rows, cols, 10), 0.02, {0.0, 0.0});
    check_fastest_against_scalar<4>(small, rng, 0.002, 0.02);
  }
  // Coarser patches: rows alone, on a map large enough for them.
  const lmp::Heightmap large(random_array(420, 410, 8), 0.02, {0.5, -1.0});
  check_fastest_against_scalar<100>(large, rng, 0.0285, 0.04);
  check_fastest_against_scalar<13>(large, rng, 0.0285, 0.2);
}

TEST_CASE("patch: a landmark appears ahead, left, right or behind as the robot turns") {
  // Flat map with one tall block 0.6 m north of the robot.
  const double res = 0.02;
  lmp::HeightArray h = lmp::HeightArray::Zero(200, 200);
  const Eigen::Vector2d robot(2.0, 2.0);
  for (int r = 0; r < 200; ++r) {
    for (int c = 0; c < 200; ++c) {
      const Eigen::Vector2d p = res * Eigen::Vector2d(c + 0.5, r + 0.5);
      if ((p - (robot + Eigen::Vector2d(0, 0.6))).cwiseAbs().maxCoeff() < 0.1) h(r, c) = 1.0f;
    }
  }
  const lmp::Heightmap map(h, res);
  constexpr int size = 100;  // 2 m at 2 cm: the block is 30 px from the robot
  auto block_pixel = [&](double heading) {
    const auto patch = lmp::extract_patch<size>(map, robot, heading, {.resolution = 0.02});
    Eigen::Index i = 0, j = 0;
    patch.maxCoeff(&i, &j);
    return std::pair<int, int>(int(i) - (size / 2 - 1), int(j) - size / 2);  // (down, right) from robot
  };
  // Facing north (+y): the block is ahead, i.e. towards row 0.
  auto [down, right] = block_pixel(pi / 2);
  CHECK(down < -20);
  CHECK(std::abs(right) <= 6);
  // Facing east (+x): north is on the robot's left, i.e. towards column 0.
  std::tie(down, right) = block_pixel(0);
  CHECK(std::abs(down) <= 6);
  CHECK(right < -20);
  // Facing west: north is on the right, the last columns.
  std::tie(down, right) = block_pixel(pi);
  CHECK(std::abs(down) <= 6);
  CHECK(right > 20);
  // Facing south: the block is behind, the last rows.
  std::tie(down, right) = block_pixel(-pi / 2);
  CHECK(down > 20);
  CHECK(std::abs(right) <= 6);
}

TEST_CASE("patch: bad geometry or pose raises lmp::Error") {
  const lmp::Heightmap map(lmp::HeightArray::Zero(4, 4), 0.1);
  CHECK_THROWS_AS((void)lmp::extract_patch<4>(map, {0.2, 0.2}, 0.0, {.resolution = 0.0}), lmp::Error);
  CHECK_THROWS_AS((void)lmp::extract_patch<4>(map, {0.2, 0.2}, 0.0, {.resolution = -1}), lmp::Error);
  CHECK_THROWS_AS((void)lmp::extract_patch<4>(map, {NAN, 0.2}, 0.0, {.resolution = 0.1}), lmp::Error);
  CHECK_THROWS_AS((void)lmp::extract_patch<4>(map, {0.2, 0.2}, INFINITY, {.resolution = 0.1}), lmp::Error);
}
