// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// Needs MuJoCo (LMP_HAVE_MUJOCO), as sim/rover.hpp.

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <lmp/data/dataset.hpp>
#include <lmp/error.hpp>
#include <lmp/random.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/sim/rover.hpp>

namespace lmp {

/// The rover's terrain families and their heights: the prior work's six first, each as high as
/// keeps the success rate of chained motions near 70% (the paper's data: 76% successful), then
/// the five beyond it, which the SE(2) rover's data adds.
inline constexpr std::array<std::pair<TerrainFamily, double>, 11> rover_family_heights{
    {{TerrainFamily::bumps, 0.5}, {TerrainFamily::holes, 0.18}, {TerrainFamily::slope_rocks, 0.3},
     {TerrainFamily::steps, 0.25}, {TerrainFamily::rails, 0.18}, {TerrainFamily::bars, 0.3},
     {TerrainFamily::hills, 1.0}, {TerrainFamily::walls, 0.4}, {TerrainFamily::ramps, 0.4},
     {TerrainFamily::pits, 0.4}, {TerrainFamily::mixed, 0.5}}};

/// The rover's terrains: 5 m x 5 m at 2 cm, the six families of the prior work in turn.
inline std::vector<data::TerrainRef> rover_terrains(std::size_t count, std::uint64_t seed) {
  const std::span heights(rover_family_heights.data(), 6);
  std::vector<data::TerrainRef> terrains;
  const auto splits = data::split_terrains(count);
  for (std::size_t t = 0; t < count; ++t) {
    data::TerrainRef ref{.generator = "family", .split = splits[t]};
    ref.obstacles.seed = ref.family.seed = seed * 1'000'003 + t;
    ref.family.family = heights[t % heights.size()].first;
    ref.family.max_height = heights[t % heights.size()].second;
    ref.family.size = 5;
    ref.family.cells = 250;
    terrains.push_back(ref);
  }
  return terrains;
}

/// The SE(2) rover's terrains (rover-se2, beyond the paper): 5 m x 5 m at 2 cm, the eleven
/// families in turn (the six above and hills, walls and curbs, ramps, pits, mixed). Terrains are
/// split by round of the families, so that every split holds every family: with 8 rounds
/// (88 terrains) 5 train, 1 validation and 2 evaluation. Fewer than 3 rounds split by terrain.
/// Each round scales the families' heights (0.7 to 1.3), the same for every split's mean with
/// 8 rounds. \throws lmp::Error for 33 terrains or more that are not whole rounds.
inline std::vector<data::TerrainRef> rover_se2_terrains(std::size_t count, std::uint64_t seed) {
  static constexpr std::array<double, 8> round_scales{0.7, 1.0, 1.3, 0.85, 1.15, 1.0, 0.85, 1.15};
  const auto& heights = rover_family_heights;
  const std::size_t families = heights.size(), rounds = (count + families - 1) / families;
  if (rounds >= 3 && count % families != 0) {
    throw Error("rover-se2: " + std::to_string(count) + " terrains are not whole rounds of its " + std::to_string(families) +
                " families (every split holds every family): use a multiple of 11, e.g. 88");
  }
  const auto splits = rounds >= 3 ? data::split_terrains(rounds) : data::split_terrains(count);
  std::vector<data::TerrainRef> terrains;
  for (std::size_t t = 0; t < count; ++t) {
    data::TerrainRef ref{.generator = "family", .split = splits[rounds >= 3 ? t / families : t]};
    ref.obstacles.seed = ref.family.seed = seed * 1'000'003 + t;
    const double scale = round_scales[(t / families) % round_scales.size()];
    ref.family = {.family = heights[t % families].first, .size = 5, .cells = 250,
                  .max_height = heights[t % families].second * scale, .seed = ref.family.seed};
    terrains.push_back(ref);
  }
  return terrains;
}

/// The rover's collection protocol (a data::ChunkCollector): from random poses (kept
/// RoverSetup::map_margin inside the map) the rover settles, then drives to targets 0.15-0.5 m
/// away in random directions, chaining up to four motions while they succeed, so that later
/// motions start with the heading the rover arrived with. Poses where it rolls over while
/// settling are drawn again. The simulator's parameters choose the controller (rover-se2:
/// RoverSteering::along_line); each record keeps the pose where its motion ended.
struct RoverCollector {
  sim::RoverParameters parameters{};

  std::vector<data::MotionRecord> operator()(const Heightmap& map, const data::Manifest& m, std::size_t c) const {
    sim::RoverSimulator simulator(map, parameters);
    Rng rng(m.chunk_seed(c));
    std::vector<data::MotionRecord> records;
    const std::size_t n = m.chunk_size(c);
    const Eigen::Vector2d margin = Eigen::Vector2d::Constant(RoverSetup::map_margin);
    const Eigen::Vector2d lo = map.origin() + margin, hi = map.origin() + map.extent() - margin;
    while (records.size() < n) {
      Pose2<double> start = simulator.settle({uniform(rng, lo.x(), hi.x()), uniform(rng, lo.y(), hi.y()), uniform(rng, -M_PI, M_PI)});
      if (simulator.up_z() < 0.5) continue;
      for (int k = 0; k < 4 && records.size() < n; ++k) {
        const double d = uniform(rng, 0.15, 0.5), a = uniform(rng, -M_PI, M_PI);
        const auto o = simulator.drive_to(start.position() + d * Eigen::Vector2d(std::cos(start.theta + a), std::sin(start.theta + a)));
        records.push_back({.terrain = std::uint32_t(m.chunk_terrain(c)), .x = start.x, .y = start.y, .theta = start.theta,
                           .motion = {d * std::cos(a), d * std::sin(a)}, .success = o.success,
                           .regression = o.success ? o.duration : 0.0, .failure = int(o.failure),
                           .end_x = o.end.x, .end_y = o.end.y, .end_theta = o.end.theta});
        if (!o.success) break;
        start = simulator.pose();
      }
    }
    return records;
  }
};

}  // namespace lmp
