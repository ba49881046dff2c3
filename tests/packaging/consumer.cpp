// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// A user's program: includes the whole library and uses a little of it.
#include <lmp/lmp.hpp>

#include <iostream>

int main() {
  const lmp::Heightmap map =
      lmp::generate_terrain({.family = lmp::TerrainFamily::bumps, .size = 2, .cells = 40, .seed = 1});
  const auto patch = lmp::extract_patch<8>(map, {1.0, 1.0}, 0.3, {.resolution = 0.05});
  const lmp::Se2Space<double> space(lmp::Box<double, 2>({0, 0}, {2, 2}));
  lmp::Rng rng(7);
  const auto q = space.sample(rng);
  std::cout << "lmp " << lmp::version_string << ": patch sum " << patch.sum() << ", sample in bounds "
            << space.contains(q) << "\n";
  return space.contains(q) && std::isfinite(patch.sum()) ? 0 : 1;
}
