// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Planners on threads sharing one network and one heightmap (read-only) give the plans they give
// alone. CI runs this file under ThreadSanitizer too (scripts/test --thread).
#include <doctest/doctest.h>

#include <memory>
#include <thread>
#include <vector>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/nn/initialise.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/planner/sst.hpp>
#include <lmp/terrain/obstacle_maps.hpp>
#include <lmp/terrain/terrain_families.hpp>

namespace {
template <class Net>
std::shared_ptr<const Net> network() {
  auto net = std::make_shared<Net>();
  lmp::nn::initialise(*net, 7);
  return net;
}

// Runs plan(seed) for seeds 0..n-1 on two threads, each thread on its own planner.
template <class Plan, class PlanFn>
std::vector<Plan> on_threads(std::size_t n, const PlanFn& plan) {
  std::vector<Plan> plans(n);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t seed = t; seed < n; seed += 2) plans[seed] = plan(seed);
    });
  }
  for (auto& t : threads) t.join();
  return plans;
}
}  // namespace

TEST_CASE("threads: RRT* planners sharing one RoverNet and map plan as they do alone") {
  using Setup = lmp::RoverSetup;
  const auto map = std::make_shared<const lmp::Heightmap>(
      lmp::generate_terrain({.family = lmp::TerrainFamily::bumps, .size = 4, .cells = 200, .seed = 1}));
  const Setup::Model model(network<Setup::Net>(), map, Setup::geometry);
  const auto plan = [&](std::size_t seed) {
    lmp::RrtStar<Setup::Space, Setup::Model, lmp::SurvivalRisk> planner(
        Setup::Space(lmp::Box<double, 2>({0, 0}, {4, 4})), model, {},
        {.tau = 0.0, .seed = seed, .budget = {.max_iterations = 150}});
    return planner.solve({1, 1}, {{2, 2}, 0.3});
  };
  const auto parallel = on_threads<lmp::Plan<Eigen::Vector2d>>(4, plan);
  for (std::size_t seed = 0; seed < 4; ++seed) {
    CAPTURE(seed);
    const auto alone = plan(seed);
    CHECK(alone.states == parallel[seed].states);
    CHECK(alone.cost == parallel[seed].cost);
    CHECK(alone.stats.tree_size > 50);
  }
}

TEST_CASE("threads: SST planners sharing one DiffDriveNet and map plan as they do alone") {
  using Setup = lmp::DiffDriveSetup;
  const auto map = std::make_shared<const lmp::Heightmap>(lmp::door_map({.size = 1.0, .wall_y = 0.5, .thickness = 0.1, .opening_x = 0.5, .opening = 0.2}));
  const Setup::Model model(network<Setup::Net>(), map, Setup::geometry);
  const Setup::System system(Setup::Space(lmp::Box<double, 2>({0, 0}, {1, 1}), Setup::heading_weight));
  const auto plan = [&](std::size_t seed) {
    lmp::Sst<Setup::System, Setup::Model, lmp::EdgeCount> planner(system, model, {},
                                                                 {.tau = 0.0, .seed = seed, .budget = {.max_iterations = 150}});
    return planner.solve({0.5, 0.2, 1.5707963}, {{0.5, 0.8, 0}, 0.1});
  };
  const auto parallel = on_threads<lmp::ControlPlan<lmp::Pose2<double>, lmp::Twist>>(4, plan);
  for (std::size_t seed = 0; seed < 4; ++seed) {
    CAPTURE(seed);
    const auto alone = plan(seed);
    CHECK(alone.states == parallel[seed].states);
    CHECK(alone.controls == parallel[seed].controls);
    CHECK(alone.stats.tree_size == parallel[seed].stats.tree_size);
    CHECK(alone.stats.tree_size > 20);
  }
}
