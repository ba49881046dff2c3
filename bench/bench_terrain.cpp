// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Patch extraction runs once per tree node in every planner: patches/s for both setups' sizes.
#include <benchmark/benchmark.h>

#include <lmp/random.hpp>
#include <lmp/terrain/patch.hpp>
#include <lmp/terrain/terrain_families.hpp>

// The scalar kernel is the baseline of the same run: the default kernel's speed-up is their ratio.
template <int Size, lmp::PatchKernel Kernel>
static void bench_extract_patch(benchmark::State& state) {
  const lmp::Heightmap map = lmp::generate_terrain({.family = lmp::TerrainFamily::bumps, .seed = 1});
  lmp::Rng rng(2);
  lmp::Patch<Size> patch;
  for (auto _ : state) {
    const double x = lmp::uniform(rng, 1, 9), y = lmp::uniform(rng, 1, 9), h = lmp::uniform(rng, -3, 3);
    lmp::extract_patch<Size>(map, {x, y}, h, {.resolution = 0.02, .subtract_centre_height = true}, patch, Kernel);
    benchmark::DoNotOptimize(patch.data());
    benchmark::ClobberMemory();
  }
  state.counters["patches_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(bench_extract_patch, 80, lmp::PatchKernel::fastest);
BENCHMARK_TEMPLATE(bench_extract_patch, 80, lmp::PatchKernel::scalar);
BENCHMARK_TEMPLATE(bench_extract_patch, 100, lmp::PatchKernel::fastest);
BENCHMARK_TEMPLATE(bench_extract_patch, 100, lmp::PatchKernel::scalar);

static void bench_generate_terrain(benchmark::State& state) {
  const auto family = static_cast<lmp::TerrainFamily>(state.range(0));
  state.SetLabel(std::string(lmp::to_string(family)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(lmp::generate_terrain({.family = family, .cells = 500, .seed = 3}));
  }
}
BENCHMARK(bench_generate_terrain)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);
