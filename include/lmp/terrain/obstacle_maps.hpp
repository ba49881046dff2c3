// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include <lmp/error.hpp>
#include <lmp/random.hpp>
#include <lmp/terrain/heightmap.hpp>

namespace lmp {

/// The paper's door scenario (Guzzi et al. 2020, Sec. V-B): a flat square map with a wall
/// across y = wall_y, `thickness` thick, with an opening `opening` wide centred at x =
/// opening_x. Defaults: 5 m x 5 m at 0.625 cm/px, a 0.625 m wall 0.2 m high at y = 2.5 m with
/// a 0.4375 m opening at x = 2.5 m.
struct DoorParameters {
  double size = 5.0;
  double resolution = 0.00625;
  double wall_y = 2.5;
  double thickness = 0.625;
  double opening_x = 2.5;
  double opening = 0.4375;
  double height = 0.2;
};

/// \throws lmp::Error for a non-positive size, resolution, thickness or height.
inline Heightmap door_map(const DoorParameters& p) {
  for (const auto& [value, what] : {std::pair{p.size, "size"}, std::pair{p.resolution, "resolution"},
                                    std::pair{p.thickness, "thickness"}, std::pair{p.height, "height"}}) {
    if (!std::isfinite(value) || !(value > 0)) throw Error(std::string("door map: ") + what + " must be finite and positive");
  }
  const double cells_wanted = std::round(p.size / p.resolution);
  if (!(cells_wanted <= double(1 << 15))) throw Error("obstacle map: cells per side must be in [8, 32768]");
  const int cells = int(cells_wanted);
  if (cells < 1) throw Error("door map: the map has no cells");
  HeightArray h = HeightArray::Zero(cells, cells);
  for (int r = 0; r < cells; ++r) {
    const double y = (r + 0.5) * p.resolution;
    if (std::abs(y - p.wall_y) > p.thickness / 2) continue;
    for (int c = 0; c < cells; ++c) {
      const double x = (c + 0.5) * p.resolution;
      if (std::abs(x - p.opening_x) > p.opening / 2) h(r, c) = float(p.height);
    }
  }
  return Heightmap(std::move(h), p.resolution);
}

/// Random obstacle maps for the differential drive's data (Sec. V-B): a walled square with
/// boxes and cylinders of random sizes and heights, a share of them low enough for the arm
/// (whose bottom is ~4 cm up) to pass over while the body (~5 mm up) cannot, and walls with a
/// door each, which make narrow passages. Deterministic from the seed.
struct ObstacleMapParameters {
  double size = 5.0;            ///< metres per side
  double resolution = 0.00625;  ///< metres per cell
  int boxes = 30;
  int cylinders = 30;
  int walls = 2;                ///< walls with one door each, across the map
  double low_share = 0.35;      ///< obstacles 1-3 cm high (under the arm)
  std::uint64_t seed = 0;
};

/// \throws lmp::Error for a non-positive size or resolution, or negative counts.
inline Heightmap random_obstacle_map(const ObstacleMapParameters& p) {
  if (!std::isfinite(p.size) || !(p.size > 0) || !std::isfinite(p.resolution) || !(p.resolution > 0)) {
    throw Error("obstacle map: size and resolution must be finite and positive");
  }
  if (p.boxes < 0 || p.cylinders < 0 || p.walls < 0) throw Error("obstacle map: counts must be non-negative");
  const double cells_wanted = std::round(p.size / p.resolution);
  if (!(cells_wanted <= double(1 << 15))) throw Error("obstacle map: cells per side must be in [8, 32768]");
  const int cells = int(cells_wanted);
  if (cells < 8 || cells > (1 << 15)) throw Error("obstacle map: cells per side must be in [8, 32768]");
  HeightArray h = HeightArray::Zero(cells, cells);
  Rng rng(p.seed);
  const auto height = [&] { return uniform01(rng) < p.low_share ? uniform(rng, 0.01, 0.03) : uniform(rng, 0.05, 0.2); };
  // Fills the cells whose centres satisfy inside(x, y) within the bounding box [x0, x1] x [y0, y1].
  const auto fill = [&](double x0, double x1, double y0, double y1, float z, auto inside) {
    const int c0 = std::max(0, int(x0 / p.resolution)), c1 = std::min(cells - 1, int(x1 / p.resolution));
    const int r0 = std::max(0, int(y0 / p.resolution)), r1 = std::min(cells - 1, int(y1 / p.resolution));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        const double x = (c + 0.5) * p.resolution, y = (r + 0.5) * p.resolution;
        if (inside(x, y)) h(r, c) = std::max(h(r, c), z);
      }
    }
  };
  const auto all = [](double, double) { return true; };
  const double border = 0.05;
  fill(0, p.size, 0, border, 0.15f, all);
  fill(0, p.size, p.size - border, p.size, 0.15f, all);
  fill(0, border, 0, p.size, 0.15f, all);
  fill(p.size - border, p.size, 0, p.size, 0.15f, all);
  for (int w = 0; w < p.walls; ++w) {  // alternately across x and across y, each with one door
    const double at = uniform(rng, 0.25, 0.75) * p.size, thickness = uniform(rng, 0.03, 0.1);
    const double door = uniform(rng, 0.25, 0.6), door_at = uniform(rng, 0.2, 0.8) * p.size;
    const float z = float(uniform(rng, 0.08, 0.2));
    const auto outside_door = [&](double along) { return std::abs(along - door_at) > door / 2; };
    if (w % 2 == 0) {
      fill(0, p.size, at - thickness / 2, at + thickness / 2, z, [&](double x, double) { return outside_door(x); });
    } else {
      fill(at - thickness / 2, at + thickness / 2, 0, p.size, z, [&](double, double y) { return outside_door(y); });
    }
  }
  for (int i = 0; i < p.boxes; ++i) {  // rotated rectangles 5-40 cm a side
    const double cx = uniform(rng, 0, p.size), cy = uniform(rng, 0, p.size);
    const double a = uniform(rng, 0.025, 0.2), b = uniform(rng, 0.025, 0.2), angle = uniform(rng, 0, M_PI);
    const double c = std::cos(angle), s = std::sin(angle), reach = std::hypot(a, b);
    const float z = float(height());
    fill(cx - reach, cx + reach, cy - reach, cy + reach, z, [&](double x, double y) {
      const double u = c * (x - cx) + s * (y - cy), v = -s * (x - cx) + c * (y - cy);
      return std::abs(u) <= a && std::abs(v) <= b;
    });
  }
  for (int i = 0; i < p.cylinders; ++i) {  // radius 3-20 cm
    const double cx = uniform(rng, 0, p.size), cy = uniform(rng, 0, p.size), radius = uniform(rng, 0.03, 0.2);
    const float z = float(height());
    fill(cx - radius, cx + radius, cy - radius, cy + radius, z,
         [&](double x, double y) { return std::hypot(x - cx, y - cy) <= radius; });
  }
  return Heightmap(std::move(h), p.resolution);
}

}  // namespace lmp
