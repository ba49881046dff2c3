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

#include <lmp/data/collect.hpp>
#include <lmp/robots/diffdrive_collection.hpp>
#include <lmp/robots/rover.hpp>
#ifdef LMP_HAVE_MUJOCO
#include <lmp/robots/rover_collection.hpp>
#endif

#include "commands.hpp"
#include "progress.hpp"
#include "runs.hpp"

namespace lmp::cli {
namespace {

// Terrains, motions and successes of one group (a split, a terrain family).
struct Tally {
  std::size_t terrains = 0, motions = 0, successes = 0;
  void print(const std::string& name) const {
    std::printf("  %-12s %2zu terrains %8zu motions, %5.1f%% successful\n", name.c_str(), terrains, motions,
                motions ? 100.0 * double(successes) / double(motions) : 0.0);
  }
};

// Motions and success rate per split and per terrain family, once the dataset is complete.
void print_summary(const data::Dataset& d) {
  std::array<Tally, 3> splits{};
  std::map<std::string, Tally> families;
  for (const auto& t : d.manifest.terrains) ++splits[std::size_t(t.split)].terrains, ++families[t.kind()].terrains;
  for (const auto& r : d.motions) {
    const auto& t = d.manifest.terrains[r.terrain];
    for (Tally* tally : {&splits[std::size_t(t.split)], &families[t.kind()]}) ++tally->motions, tally->successes += r.success;
  }
  for (std::size_t s = 0; s < 3; ++s) splits[s].print(data::split_names[s]);
  if (families.size() > 1) {
    std::printf("per terrain family:\n");
    for (const auto& [name, tally] : families) tally.print(name);
  }
}

}  // namespace

Command collect_command() {
  Command c("collect", "Collects labelled local motions in simulation on generated terrains, in chunks:\n"
                       "an interrupted run resumes where it stopped, and shards (--shard i/n, e.g. one\n"
                       "per machine, all writing into the same --out) split the chunks between them.\n"
                       "The same seed gives the same dataset for any thread count or sharding.\n"
                       "  diffdrive: the kinematic differential drive with an arm, on random obstacle maps\n"
                       "  rover:     a skid-steer rover in MuJoCo on the six terrain families (needs MuJoCo)\n"
                       "  rover-se2: the rover turning in place, then tracking the line to its target, on\n"
                       "             eleven families (also hills, walls and curbs, ramps, pits, mixed);\n"
                       "             each motion records the pose where it ended");
  c.required("setup", "diffdrive|rover|rover-se2", "robot and simulator")
      .required("terrains", "N", "terrains (split 1/4 evaluation, 1/6 validation, the rest train: by terrain,\n"
                                 "rover-se2 by round of its 11 families, so N a multiple of 11, e.g. 88)")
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
  const bool rover = setup == RoverSetup::name || setup == RoverSe2Setup::name;
  if (!rover && setup != DiffDriveSetup::name) c.fail("--setup must be diffdrive, rover or rover-se2, got '" + setup + "'");
#ifndef LMP_HAVE_MUJOCO
  if (rover) c.fail("this lmp was built without MuJoCo (apt-get install libmujoco-dev libqhull-dev, reconfigure)");
#endif
  data::Manifest m = setup == RoverSetup::name      ? data::Manifest::of<RoverSetup>()
                     : setup == RoverSe2Setup::name ? data::Manifest::of<RoverSe2Setup>()
                                                    : data::Manifest::of<DiffDriveSetup>();
  m.end_pose = setup == RoverSe2Setup::name;
  m.seed = c.seed("seed");
  m.motions = c.count("motions", std::int64_t(1) << 34);
  m.motions_per_chunk = c.count("chunk", 1'000'000);
  const int threads = int(c.count("threads", 256));
  const std::size_t terrains = c.count("terrains", 100'000);
#ifdef LMP_HAVE_MUJOCO
  m.terrains = setup == RoverSetup::name      ? rover_terrains(terrains, m.seed)
               : setup == RoverSe2Setup::name ? rover_se2_terrains(terrains, m.seed)
                                              : diffdrive_terrains(terrains, m.seed);
#else
  m.terrains = diffdrive_terrains(terrains, m.seed);
#endif
  const auto [shard, shards] = shard_of(c);
  const data::DatasetDirectory dir(c.text("out"));
  dir.create_or_check(m);
  const data::ShardPlan plan = data::plan_shard(dir, m, shard, shards);
  std::cout << "collecting " << m.motions << " " << setup << " motions on " << m.terrains.size() << " terrains into "
            << c.text("out") << ": " << m.chunks() << " chunks, shard " << shard << "/" << shards << " holds "
            << plan.motions << " motions, " << plan.motions_done << " already there\n";
  ProgressBar progress("motions", plan.motions, plan.motions_done);
  const auto on_chunk = [&](std::size_t k) { progress.add(m.chunk_size(k)); };
#ifdef LMP_HAVE_MUJOCO
  if (rover) {
    data::collect_chunks(dir, m, plan.missing, threads, RoverCollector{rover_parameters(setup)}, on_chunk);
  } else {
    data::collect_chunks(dir, m, plan.missing, threads, DiffDriveCollector{}, on_chunk);
  }
#else
  data::collect_chunks(dir, m, plan.missing, threads, DiffDriveCollector{}, on_chunk);
#endif
  progress.finish();
  std::cout << "wrote " << plan.missing.size() << " chunks to " << c.text("out") << "\n";
  if (data::complete(dir, m)) print_summary(data::read_dataset(c.text("out")));
  return 0;
}

}  // namespace lmp::cli
