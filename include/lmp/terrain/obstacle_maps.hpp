// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <string>

#include <lmp/error.hpp>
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
  const int cells = int(std::lround(p.size / p.resolution));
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

}  // namespace lmp
