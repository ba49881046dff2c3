// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Data collection throughput: labelled 1 s motions of the kinematic differential drive per
// second on one core (target: >= 10,000), on the random obstacle maps the datasets use.
#include <benchmark/benchmark.h>

#include <lmp/sim/diffdrive.hpp>
#include <lmp/terrain/obstacle_maps.hpp>

static void diffdrive_collection(benchmark::State& state) {
  const auto map = lmp::random_obstacle_map({.seed = 1});
  const lmp::sim::DiffDriveSimulator sim(map);
  lmp::Rng rng(2);
  std::size_t motions = 0, contacts = 0;
  for (auto _ : state) {
    const auto log = lmp::sim::collect_segments(sim, {.segments = 1000}, rng);
    motions += log.size();
    for (const auto& s : log) contacts += !s.success;
  }
  state.counters["motions/s"] = benchmark::Counter(double(motions), benchmark::Counter::kIsRate);
  state.counters["contact share"] = double(contacts) / double(motions);
}
BENCHMARK(diffdrive_collection)->Unit(benchmark::kMillisecond);
