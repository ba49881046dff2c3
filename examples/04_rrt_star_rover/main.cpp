// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// RRT* over the plane with the rover's network on a procedurally generated rough terrain, as
// in Guzzi et al. 2020 (Sec. V-A): the heading stays fixed, every motion goes to a target
// 0.15-0.5 m away, and the path minimises the survival risk. Pass the shipped model,
// models/rover.safetensors; without weights the network is freshly initialised, and its
// estimates mean nothing. The budget is SECONDS of wall time, or ITERATIONS if they end first.
// Exits with 3 when no path was found.
//
//   lmp_example_rrt_star_rover [SECONDS [WEIGHTS.safetensors [ITERATIONS]]]
#include <lmp/cost/edge_costs.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/nn/initialise.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/terrain/terrain_families.hpp>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>

namespace {
using Setup = lmp::RoverSetup;
using Planner = lmp::RrtStar<Setup::Space, Setup::Model, lmp::SurvivalRisk>;
}  // namespace

int main(int argc, char** argv) try {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  const std::size_t iterations = argc > 3 ? std::size_t(std::atoll(argv[3])) : std::numeric_limits<std::size_t>::max();
  auto net = std::make_shared<Setup::Net>();
  if (argc > 2) {
    lmp::nn::load_weights(*net, argv[2]);
  } else {
    lmp::nn::initialise(*net, 1);
  }
  std::printf("configuration: RrtStar<R2Space, CnnModel<RoverNet, FixedHeadingTargets>, SurvivalRisk>, "
              "range %.2f, tau %.2f, %s weights, %.1f s\n", Setup::range, Setup::tau, argc > 2 ? "trained" : "untrained",
              seconds);
  auto map = std::make_shared<const lmp::Heightmap>(
      lmp::generate_terrain({.family = lmp::TerrainFamily::bumps, .size = 10, .cells = 500, .max_height = 0.1, .seed = 3}));
  const Setup::Model model(net, map, Setup::geometry, {.heading = 0.0});
  Planner planner(Setup::Space(lmp::Box<double, 2>({0.5, 0.5}, {9.5, 9.5})), model, {},
                  {.range = Setup::range,
                   .tau = Setup::tau,
                   .min_radius = Setup::min_radius,
                   .seed = 1,
                   .budget = {.max_iterations = iterations, .max_wall_seconds = seconds}});
  const auto plan = planner.solve({1, 1}, {{8, 8}, Setup::goal_tolerance});
  const auto& s = plan.stats;
  std::printf("%zu iterations, %zu nodes, %zu features and %zu head calls, %zu edges out of range\n", s.iterations,
              s.tree_size, s.features_calls, s.estimate_calls, s.rejected_out_of_range);
  if (plan.solved) {
    std::printf("path of %zu motions: success probability %.3f, expected duration %.1f s\n", plan.estimates.size(),
                plan.success_probability(), plan.expected_duration());
  } else {
    std::printf("no path found within the budget\n");
    return 3;
  }
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
