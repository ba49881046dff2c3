// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// SST over SE(2) with the Mighty Thymio network of Guzzi et al. 2020: a differential-drive robot
// plans through the door of a 5 m x 5 m room with unicycle controls held 1 s, keeping edges the
// network deems safe (p > 0.98). Pass the shipped model, models/diffdrive.safetensors; without
// weights the network is freshly initialised, and its estimates mean nothing. The budget is
// SECONDS of wall time, or ITERATIONS if they end first (the same seed and iterations give the
// same plan). Exits with 3 when no path was found.
//
//   lmp_example_sst_diffdrive [SECONDS [WEIGHTS.safetensors [ITERATIONS]]]
#include <lmp/cost/edge_costs.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/nn/initialise.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/planner/sst.hpp>
#include <lmp/terrain/obstacle_maps.hpp>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>

namespace {
using Setup = lmp::DiffDriveSetup;
using Planner = lmp::Sst<Setup::System, Setup::Model, lmp::EdgeCount>;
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
  std::printf("configuration: Sst<UnicycleSystem, CnnModel<DiffDriveNet, UnicycleControls>, EdgeCount>, "
              "tau %.2f, %s weights, %.1f s\n", Setup::tau, argc > 2 ? "trained" : "untrained", seconds);
  auto map = std::make_shared<const lmp::Heightmap>(lmp::door_map({}));
  const Setup::Model model(net, map, Setup::geometry);
  const Setup::System system(Setup::Space(lmp::Box<double, 2>({0, 0}, {5, 5}), Setup::heading_weight));
  Planner planner(system, model, {}, {.tau = Setup::tau, .seed = 1, .budget = {.max_iterations = iterations, .max_wall_seconds = seconds}});
  const auto plan = planner.solve({1.5, 4.0, -1.5708}, {{4.0, 2.0, 0.0}, 0.1});
  const auto& s = plan.stats;
  std::printf("%zu iterations, %zu live nodes (%zu pruned), %zu features and %zu head calls\n", s.iterations,
              s.tree_size, s.pruned, s.features_calls, s.estimate_calls);
  if (plan.solved) {
    std::printf("path of %zu controls: success probability %.3f\n", plan.controls.size(), plan.success_probability());
  } else {
    std::printf("no path found within the budget\n");
    return 3;
  }
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
