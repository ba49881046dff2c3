// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Long runs stay within a documented memory bound per tree node (README, "Planning"): the peak
// heap growth during solve(), over the final tree size. The bounds allow for the moment a node
// vector doubles (old and new buffers both alive: up to 3 nodes' worth per node). Its own executable, since it replaces
// the global operator new to measure the heap.
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/planner/rrt.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/planner/sst.hpp>

#include "fixtures/disc_world.hpp"
#include "fixtures/wall_world.hpp"

namespace {
std::atomic<std::size_t> live{0}, peak{0};
void count(void* p) {
  const std::size_t now = live += malloc_usable_size(p);
  std::size_t seen = peak.load();
  while (now > seen && !peak.compare_exchange_weak(seen, now)) {
  }
}
}  // namespace

void* operator new(std::size_t n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  count(p);
  return p;
}
void operator delete(void* p) noexcept {
  if (p) live -= malloc_usable_size(p);
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

namespace {
// Runs plan() and reports the peak heap growth per node of the tree it returns.
template <class F>
double bytes_per_node(F plan) {
  const std::size_t before = live.load();
  peak = before;
  const std::size_t nodes = plan();
  return double(peak.load() - before) / double(nodes);
}

int check(const char* what, double measured, double bound) {
  std::printf("%-44s %7.1f bytes per node (bound %4.0f)\n", what, measured, bound);
  return measured <= bound ? 0 : 1;
}
}  // namespace

int main() {
  const auto space = lmp::test::disc_world_space();
  int failures = 0;
  failures += check("Rrt, R^2, 100,000 iterations", bytes_per_node([&] {
                      lmp::Rrt<lmp::R2Space<double>, lmp::test::DiscModel, lmp::PathLength> p(
                          space, {}, {}, {.budget = {.max_iterations = 100'000}});
                      return p.solve({1, 1}, {{5, 5}, 0.3}).stats.tree_size;  // unreachable: runs to the end
                    }),
                    320);
  failures += check("RrtStar, R^2, 50,000 iterations", bytes_per_node([&] {
                      lmp::RrtStar<lmp::R2Space<double>, lmp::test::DiscModel, lmp::PathLength> p(
                          space, {}, {}, {.budget = {.max_iterations = 50'000}});
                      return p.solve({1, 1}, {{9, 9}, 0.3}).stats.tree_size;
                    }),
                    480);
  failures += check("Sst, SE(2), 100,000 iterations (per live node)", bytes_per_node([&] {
                      lmp::Sst<lmp::UnicycleSystem, lmp::test::WallModel, lmp::EdgeCount> p(
                          lmp::test::room_system(), {.wall = false}, {}, {.budget = {.max_iterations = 100'000}});
                      return p.solve({1.0, 0.4, 1.57}, {{1.0, 1.6, 0}, 0.1}).stats.tree_size;
                    }),
                    1024);
  return failures;
}
