// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Generates a terrain, cuts the robot-centred patch a planner would feed its model, and prints
// it as characters: the robot stands in the middle and faces up (row 0 is ahead of it).
#include <lmp/terrain/patch.hpp>
#include <lmp/terrain/terrain_families.hpp>

#include <cstdio>

int main() {
  const lmp::Heightmap map =
      lmp::generate_terrain({.family = lmp::TerrainFamily::bars, .size = 10, .cells = 500, .seed = 4});
  constexpr int size = 32;
  const double x = 5, y = 5, heading = 0.5;  // metres, radians
  const auto patch = lmp::extract_patch<size>(map, {x, y}, heading,
                                              {.resolution = 0.05, .subtract_centre_height = true});
  std::printf("patch at (%.1f, %.1f), heading %.2f rad: %d x %d px at 5 cm, height under the robot "
              "subtracted\n", x, y, heading, size, size);
  const char* shades = " .:-=+*#%@";
  const float lo = patch.minCoeff(), hi = patch.maxCoeff();
  for (int i = 0; i < size; ++i) {
    for (int j = 0; j < size; ++j) {
      const bool robot = i == size / 2 - 1 && j == size / 2;
      const int k = hi > lo ? static_cast<int>(9.0f * (patch(i, j) - lo) / (hi - lo)) : 0;
      std::putchar(robot ? 'R' : shades[k]);
      std::putchar(robot ? 'R' : shades[k]);
    }
    std::putchar('\n');
  }
  std::printf("heights %.3f .. %.3f m relative to the robot\n", double(lo), double(hi));
}
