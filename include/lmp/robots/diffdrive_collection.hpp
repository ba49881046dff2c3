// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cstdint>
#include <vector>

#include <lmp/data/dataset.hpp>
#include <lmp/random.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/sim/diffdrive.hpp>

namespace lmp {

/// The differential drive's terrains: random obstacle maps, split by terrain.
inline std::vector<data::TerrainRef> diffdrive_terrains(std::size_t count, std::uint64_t seed) {
  std::vector<data::TerrainRef> terrains;
  const auto splits = data::split_terrains(count);
  for (std::size_t t = 0; t < count; ++t) {
    data::TerrainRef ref{.generator = "obstacles", .split = splits[t]};
    ref.obstacles.seed = ref.family.seed = seed * 1'000'003 + t;
    terrains.push_back(ref);
  }
  return terrains;
}

/// The differential drive's collection protocol (a data::ChunkCollector): one run of the
/// paper's controller on the chunk's terrain, from the chunk's own seed.
struct DiffDriveCollector {
  std::vector<data::MotionRecord> operator()(const Heightmap& map, const data::Manifest& m, std::size_t c) const {
    const sim::DiffDriveSimulator simulator(map);
    Rng rng(m.chunk_seed(c));
    const auto log = sim::collect_segments(simulator, {.segments = m.chunk_size(c)}, rng);
    std::vector<data::MotionRecord> records;
    records.reserve(log.size());
    for (const auto& s : log) {
      records.push_back({std::uint32_t(m.chunk_terrain(c)), s.start.x, s.start.y, s.start.theta, {s.control.v, s.control.omega},
                         s.success, s.distance, int(s.success ? sim::Failure::none : sim::Failure::contact), 0, 0, 0});
    }
    return records;
  }
};

}  // namespace lmp
