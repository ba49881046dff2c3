// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Plan pictures a person can read: however dense the tree, it only tints the terrain, and the
// path, the start and the goal stay visible in their own colours.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include <lmp/random.hpp>
#include <lmp/viz/plan_picture.hpp>

namespace {
// The picture's RGB at world point p (one pixel per cell, top row = largest y).
std::array<int, 3> at(const lmp::Image& image, const lmp::Heightmap& map, Eigen::Vector2d p) {
  const int x = int((p.x() - map.origin().x()) / map.resolution());
  const int y = image.height - 1 - int((p.y() - map.origin().y()) / map.resolution());
  const std::size_t i = 3 * (std::size_t(y) * std::size_t(image.width) + std::size_t(x));
  return {image.samples[i], image.samples[i + 1], image.samples[i + 2]};
}
}  // namespace

TEST_CASE("plan picture: a 20,000-edge tree tints the terrain by at most 45%; path, start and goal stay visible") {
  const lmp::Heightmap map(lmp::HeightArray::Zero(200, 200), 0.05);  // 10 m, flat
  const lmp::Image terrain = lmp::hillshade(map);
  // A tree dense enough to cover every pixel many times, of red (p = 0) edges.
  lmp::Rng rng(1);
  std::vector<lmp::TreeEdge<Eigen::Vector2d>> tree;
  for (int i = 0; i < 20'000; ++i) {
    const Eigen::Vector2d a(lmp::uniform(rng, 0, 10), lmp::uniform(rng, 0, 10));
    tree.push_back({a, a + Eigen::Vector2d(lmp::uniform(rng, -0.4, 0.4), lmp::uniform(rng, -0.4, 0.4)), 0.0});
  }
  const std::vector<Eigen::Vector2d> path{{1, 1}, {5, 1}, {5, 8}};
  const std::vector<double> success{1.0, 1.0};
  const Eigen::Vector2d goal(5, 8);
  const lmp::Image picture = lmp::plan_picture(map, tree, path, success, goal, 0.5);
  REQUIRE(picture.width == 200);
  REQUIRE(picture.height == 200);
  // Away from the path and the markers, every pixel is the terrain moved at most 45% of the
  // way towards the tree's red, and the dense tree did move it.
  int tinted = 0;
  for (int y = 0; y < 200; ++y) {
    for (int x = 0; x < 200; ++x) {
      const Eigen::Vector2d p(0.05 * (x + 0.5), 0.05 * (199 - y + 0.5));
      if (p.y() < 2 || (std::abs(p.x() - 5) < 1 && p.y() < 9.5)) continue;  // near the path and the goal
      const auto rgb = at(picture, map, p);
      const std::size_t i = 3 * (std::size_t(y) * 200 + std::size_t(x));
      const auto red = lmp::probability_colour(0);
      for (std::size_t c = 0; c < 3; ++c) {
        const double shade = terrain.samples[i + c], farthest = shade + 0.45 * (255 * red[c] - shade);
        CHECK(rgb[c] >= std::min(shade, farthest) - 1);  // one unit for rounding
        CHECK(rgb[c] <= std::max(shade, farthest) + 1);
      }
      tinted += rgb != std::array<int, 3>{terrain.samples[i], terrain.samples[i + 1], terrain.samples[i + 2]};
    }
  }
  CHECK(tinted > 10'000);
  // The path's middle is drawn in its own colour (p = 1: green), opaque.
  const auto green = lmp::probability_colour(1);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(3, 1), Eigen::Vector2d(5, 4.5)}) {
    const auto rgb = at(picture, map, p);
    for (std::size_t c = 0; c < 3; ++c) CHECK(std::abs(rgb[c] - int(255 * green[c])) <= 1);
  }
  // The start is blue, the goal's ring magenta.
  const auto start = at(picture, map, {1, 1});
  CHECK(start[2] > 200);
  CHECK(start[0] < 60);
  const auto ring = at(picture, map, goal + Eigen::Vector2d(-0.5, 0));
  CHECK(ring[0] > 180);
  CHECK(ring[2] > 180);
  CHECK(ring[1] < 60);
}
