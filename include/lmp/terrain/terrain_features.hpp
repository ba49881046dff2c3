// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include <lmp/random.hpp>
#include <lmp/terrain/heightmap.hpp>

// Man-made and geological features drawn into arrays of heights above (or depths below) the
// ground, in metres (origin 0, square cells): walls and curbs, plateaus reached by ramps, pits.
// Overlapping features take the larger value; the terrain families add them to the ground.
namespace lmp::detail {

/// Calls f(cell, u, v) for each cell centre within the rectangle of half extents (half_u,
/// half_v) centred at (cx, cy) and turned by `angle`, with (u, v) the centre in its frame.
template <class F>
void for_each_cell_in_rectangle(HeightArray& h, double resolution, double cx, double cy, double angle, double half_u,
                                double half_v, F&& f) {
  const double ca = std::cos(angle), sa = std::sin(angle);
  const double reach = std::hypot(half_u, half_v);
  // Clamped before the cast, so that absurd sizes (a 1e9 m ramp) cannot overflow an int.
  const auto index = [&](double x) { return static_cast<int>(std::clamp(std::floor(x / resolution), -1.0, 1e9)); };
  const int c0 = std::max(0, index(cx - reach)), c1 = std::min(static_cast<int>(h.cols()) - 1, index(cx + reach));
  const int r0 = std::max(0, index(cy - reach)), r1 = std::min(static_cast<int>(h.rows()) - 1, index(cy + reach));
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const double dx = (c + 0.5) * resolution - cx, dy = (r + 0.5) * resolution - cy;
      const double u = dx * ca + dy * sa, v = -dx * sa + dy * ca;
      if (std::abs(u) <= half_u && std::abs(v) <= half_v) f(h(r, c), u, v);
    }
  }
}

/// A straight block of the given height above the ground, `length` long and `width` wide, at a
/// random place and direction: a wall when high, a curb when low.
inline void add_block(HeightArray& h, double resolution, double size, Rng& rng, double length, double width, double height) {
  const double cx = uniform(rng, 0, size), cy = uniform(rng, 0, size), angle = uniform(rng, 0, std::numbers::pi);
  for_each_cell_in_rectangle(h, resolution, cx, cy, angle, length / 2, width / 2, [&](float& cell, double, double) {
    cell = std::max(cell, static_cast<float>(height));
  });
}

/// A rectangular plateau `height` high (0.8-2.4 m a side) with a ramp of `slope` radians up to
/// one of its sides; the other sides drop as cliffs.
inline void add_ramped_plateau(HeightArray& h, double resolution, double size, Rng& rng, double height, double slope) {
  const double cx = uniform(rng, 0, size), cy = uniform(rng, 0, size), angle = uniform(rng, 0, 2 * std::numbers::pi);
  const double half_u = 0.5 * uniform(rng, 0.8, 2.4), half_v = 0.5 * uniform(rng, 0.8, 2.4);
  const double ramp = height / std::tan(slope);
  // The rectangle spans the plateau and, along +u, its ramp.
  const double shift = ramp / 2;
  for_each_cell_in_rectangle(h, resolution, cx + shift * std::cos(angle), cy + shift * std::sin(angle), angle,
                             half_u + ramp / 2, half_v, [&](float& cell, double u, double) {
                               const double beyond = u + shift - half_u;  // metres down the ramp from the plateau
                               const double z = beyond <= 0 ? height : height * (1 - beyond / ramp);
                               cell = std::max(cell, static_cast<float>(z));
                             });
}

/// A round pit of the given radius and depth (drawn into an array of depths) whose wall slopes
/// over `wall` metres: steep when a few centimetres, a gentle bowl when wide.
inline void add_pit(HeightArray& depths, double resolution, double size, Rng& rng, double radius, double depth, double wall) {
  const double cx = uniform(rng, 0, size), cy = uniform(rng, 0, size);
  for_each_cell_in_rectangle(depths, resolution, cx, cy, 0, radius, radius, [&](float& cell, double u, double v) {
    const double t = std::clamp((radius - std::hypot(u, v)) / wall, 0.0, 1.0);
    cell = std::max(cell, static_cast<float>(depth * t * t * (3 - 2 * t)));
  });
}

}  // namespace lmp::detail
