// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// lmp collect: labelled motions from simulation, in chunks that can be resumed and sharded.

#include <array>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <lmp/data/dataset.hpp>
#include <lmp/parallel.hpp>
#include <lmp/sim/diffdrive.hpp>
#ifdef LMP_HAVE_MUJOCO
#include <lmp/sim/rover.hpp>
#endif

#include "commands.hpp"
#include "progress.hpp"

namespace lmp::cli {
namespace {

// The motions of chunk c of a differential-drive dataset: one run of the paper's controller on
// the chunk's terrain, from the chunk's own seed.
std::vector<data::MotionRecord> diffdrive_chunk(const Heightmap& map, const data::Manifest& m, std::size_t c) {
  const sim::DiffDriveSimulator simulator(map);
  Rng rng(m.chunk_seed(c));
  const auto log = sim::collect_segments(simulator, {.segments = m.chunk_size(c)}, rng);
  std::vector<data::MotionRecord> records;
  records.reserve(log.size());
  for (const auto& s : log) {
    records.push_back({std::uint32_t(m.chunk_terrain(c)), s.start.x, s.start.y, s.start.theta, {s.control.v, s.control.omega},
                       s.success, s.distance, s.success ? data::Failure::none : data::Failure::contact});
  }
  return records;
}

// Motions and success rate per split, once the dataset is complete.
void print_summary(const data::Dataset& d) {
  std::array<std::size_t, 3> motions{}, successes{}, terrains{};
  for (const auto& t : d.manifest.terrains) ++terrains[std::size_t(t.split)];
  for (const auto& r : d.motions) {
    const auto s = std::size_t(d.manifest.terrains[r.terrain].split);
    ++motions[s];
    successes[s] += r.success;
  }
  for (std::size_t s = 0; s < 3; ++s) {
    std::printf("  %-10s %2zu terrains %8zu motions, %5.1f%% successful\n", data::split_names[s], terrains[s], motions[s],
                motions[s] ? 100.0 * double(successes[s]) / double(motions[s]) : 0.0);
  }
}

#ifdef LMP_HAVE_MUJOCO
// The motions of chunk c of a rover dataset: from random poses (kept 0.7 m inside the map) the
// rover settles, then drives to targets 0.15-0.5 m away in random directions, chaining up to
// four motions while they succeed. Poses where it rolls over while settling are drawn again.
std::vector<data::MotionRecord> rover_chunk(const Heightmap& map, const data::Manifest& m, std::size_t c) {
  sim::RoverSimulator simulator(map);
  Rng rng(m.chunk_seed(c));
  std::vector<data::MotionRecord> records;
  const std::size_t n = m.chunk_size(c);
  const Eigen::Vector2d lo = map.origin() + Eigen::Vector2d(0.7, 0.7), hi = map.origin() + map.extent() - Eigen::Vector2d(0.7, 0.7);
  while (records.size() < n) {
    Pose2<double> start = simulator.settle({uniform(rng, lo.x(), hi.x()), uniform(rng, lo.y(), hi.y()), uniform(rng, -M_PI, M_PI)});
    if (simulator.up_z() < 0.5) continue;
    for (int k = 0; k < 4 && records.size() < n; ++k) {
      const double d = uniform(rng, 0.15, 0.5), a = uniform(rng, -M_PI, M_PI);
      const auto o = simulator.drive_to(start.position() + d * Eigen::Vector2d(std::cos(start.theta + a), std::sin(start.theta + a)));
      records.push_back({std::uint32_t(m.chunk_terrain(c)), start.x, start.y, start.theta, {d * std::cos(a), d * std::sin(a)},
                         o.success, o.success ? o.duration : 0.0, o.failure});
      if (!o.success) break;
      start = simulator.pose();
    }
  }
  return records;
}
#endif

// "i/n" for --shard.
std::pair<std::size_t, std::size_t> shard_of(const Command& c) {
  const std::string text = c.text("shard");
  const auto slash = text.find('/');
  std::size_t i = 0, n = 0;
  const auto parse = [&](std::string_view s, std::size_t& v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && end == s.data() + s.size() && !s.empty();
  };
  if (slash == std::string::npos || !parse(std::string_view(text).substr(0, slash), i) ||
      !parse(std::string_view(text).substr(slash + 1), n) || n == 0 || i >= n) {
    c.fail("--shard needs i/n with 0 <= i < n, got '" + text + "'");
  }
  return {i, n};
}

}  // namespace

Command collect_command() {
  Command c("collect", "Collects labelled local motions in simulation on generated terrains, in chunks:\n"
                       "an interrupted run resumes where it stopped, and shards (--shard i/n, e.g. one\n"
                       "per machine, all writing into the same --out) split the chunks between them.\n"
                       "The same seed gives the same dataset for any thread count or sharding.\n"
                       "  diffdrive: the kinematic differential drive with an arm, on random obstacle maps\n"
                       "  rover:     a skid-steer rover in MuJoCo on the terrain families (needs MuJoCo)");
  c.required("setup", "diffdrive|rover", "robot and simulator")
      .required("terrains", "N", "terrains (split by terrain: 1/4 evaluation, 1/6 validation, the rest train)")
      .required("motions", "M", "motions in the whole dataset")
      .option("seed", "S", "random seed of terrains and motions", "0")
      .option("threads", "T", "worker threads", "1")
      .option("shard", "i/n", "collect only the chunks c with c mod n = i", "0/1")
      .option("chunk", "K", "motions per chunk file", "1000")
      .required("out", "DIR", "dataset directory (dataset.json, chunks/)");
  return c;
}

int run_collect(const Command& c) {
  const std::string setup = c.text("setup");
  if (setup != "diffdrive" && setup != "rover") c.fail("--setup must be diffdrive or rover, got '" + setup + "'");
#ifndef LMP_HAVE_MUJOCO
  if (setup == "rover") c.fail("this lmp was built without MuJoCo (apt-get install libmujoco-dev libqhull-dev, reconfigure)");
#endif
  data::Manifest m;
  m.setup = setup;
  m.seed = c.seed("seed");
  m.motions = c.count("motions", std::int64_t(1) << 34);
  m.motions_per_chunk = c.count("chunk", 1'000'000);
  const std::size_t threads = c.count("threads", 256);
  const auto splits = data::split_terrains(c.count("terrains", 100'000));
  for (std::size_t t = 0; t < splits.size(); ++t) {
    data::TerrainRef ref{.generator = setup == "rover" ? "family" : "obstacles", .split = splits[t]};
    ref.obstacles.seed = ref.family.seed = m.seed * 1'000'003 + t;
    if (setup == "rover") {
      // 5 m x 5 m at 2 cm, the families in turn, each as high as keeps the success rate of
      // the chained motions near 70% (the paper's data: 76% successful).
      static constexpr std::array<std::pair<TerrainFamily, double>, 6> heights{
          {{TerrainFamily::bumps, 0.5}, {TerrainFamily::holes, 0.18}, {TerrainFamily::slope_rocks, 0.3},
           {TerrainFamily::steps, 0.25}, {TerrainFamily::rails, 0.18}, {TerrainFamily::bars, 0.3}}};
      ref.family.family = heights[t % heights.size()].first;
      ref.family.max_height = heights[t % heights.size()].second;
      ref.family.size = 5;
      ref.family.cells = 250;
    }
    m.terrains.push_back(ref);
  }
  const auto [shard, shards] = shard_of(c);
  const data::DatasetDirectory dir(c.text("out"));
  dir.create_or_check(m);

  std::vector<std::size_t> todo;
  std::size_t done_motions = 0, mine = 0;
  for (std::size_t k = 0; k < m.chunks(); ++k) {
    if (k % shards != shard) continue;
    mine += m.chunk_size(k);
    if (dir.has_chunk(k)) {
      done_motions += m.chunk_size(k);
    } else {
      todo.push_back(k);
    }
  }
  std::cout << "collecting " << m.motions << " " << setup << " motions on " << m.terrains.size() << " terrains into "
            << c.text("out") << ": " << m.chunks() << " chunks, shard " << shard << "/" << shards << " holds " << mine
            << " motions, " << done_motions << " already there\n";
  ProgressBar progress("motions", mine, done_motions);
  // A chunk depends only on the seed and its number, so any thread may collect it.
  using Terrains = std::map<std::size_t, std::unique_ptr<Heightmap>>;  // each thread's terrains
  parallel_for(todo.size(), int(threads), [] { return Terrains{}; },
               [&](std::size_t i, Terrains& maps) {
                 const std::size_t k = todo[i];
                 auto& map = maps[m.chunk_terrain(k)];
                 if (!map) map = std::make_unique<Heightmap>(m.terrains[m.chunk_terrain(k)].make());
#ifdef LMP_HAVE_MUJOCO
                 dir.write_chunk(k, setup == "rover" ? rover_chunk(*map, m, k) : diffdrive_chunk(*map, m, k));
#else
                 dir.write_chunk(k, diffdrive_chunk(*map, m, k));
#endif
               },
               [&](std::size_t i) { progress.add(m.chunk_size(todo[i])); });
  progress.finish();
  std::cout << "wrote " << todo.size() << " chunks to " << c.text("out") << "\n";
  bool complete = true;
  for (std::size_t k = 0; k < m.chunks(); ++k) complete = complete && dir.has_chunk(k);
  if (complete) print_summary(data::read_dataset(c.text("out")));
  return 0;
}

}  // namespace lmp::cli
