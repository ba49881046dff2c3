// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <concepts>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include <lmp/data/dataset.hpp>
#include <lmp/error.hpp>
#include <lmp/parallel.hpp>
#include <lmp/terrain/heightmap.hpp>

namespace lmp::data {

/// A collection protocol: the records of chunk c of dataset m, collected on terrain `map` (the
/// chunk's) from the chunk's own seed, m.chunk_seed(c), so that a chunk is the same on any
/// thread, shard or machine.
template <class F>
concept ChunkCollector = requires(const F& f, const Heightmap& map, const Manifest& m, std::size_t c) {
  { f(map, m, c) } -> std::convertible_to<std::vector<MotionRecord>>;
};

/// The chunks of one shard of a dataset (chunks c with c mod shards = shard), and which of them
/// a directory already holds.
struct ShardPlan {
  std::vector<std::size_t> missing;  ///< chunks still to collect
  std::size_t motions = 0;           ///< in the shard's chunks
  std::size_t motions_done = 0;      ///< in its chunks already on disk
};

/// \throws lmp::Error unless 0 <= shard < shards.
inline ShardPlan plan_shard(const DatasetDirectory& dir, const Manifest& m, std::size_t shard = 0, std::size_t shards = 1) {
  if (shards == 0 || shard >= shards) throw Error("collect: shard " + std::to_string(shard) + " of " + std::to_string(shards));
  ShardPlan plan;
  for (std::size_t c = shard; c < m.chunks(); c += shards) {
    plan.motions += m.chunk_size(c);
    if (dir.has_chunk(c)) {
      plan.motions_done += m.chunk_size(c);
    } else {
      plan.missing.push_back(c);
    }
  }
  return plan;
}

/// Collects `chunks` of dataset m into `dir` on `threads` threads, each chunk written atomically
/// as soon as it is done (an interrupted collection loses only the chunks in progress; run it
/// again to resume). Each thread makes a terrain once and keeps it for its later chunks.
/// `on_chunk(c)` runs after chunk c is written, under a lock (progress bars).
template <ChunkCollector Collect>
void collect_chunks(const DatasetDirectory& dir, const Manifest& m, const std::vector<std::size_t>& chunks, int threads,
                    const Collect& collect, const std::function<void(std::size_t)>& on_chunk = {}) {
  dir.create_or_check(m);
  using Terrains = std::map<std::size_t, std::unique_ptr<Heightmap>>;
  parallel_for(chunks.size(), threads, [] { return Terrains{}; },
               [&](std::size_t i, Terrains& terrains) {
                 const std::size_t c = chunks[i], t = m.chunk_terrain(c);
                 auto& map = terrains[t];
                 if (!map) map = std::make_unique<Heightmap>(m.terrains[t].make());
                 dir.write_chunk(m, c, collect(*map, m, c));
               },
               [&](std::size_t i) {
                 if (on_chunk) on_chunk(chunks[i]);
               });
}

/// Whether every chunk of the dataset is on disk.
inline bool complete(const DatasetDirectory& dir, const Manifest& m) {
  for (std::size_t c = 0; c < m.chunks(); ++c) {
    if (!dir.has_chunk(c)) return false;
  }
  return true;
}

}  // namespace lmp::data
