// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// lmp experiment door: the differential drive's door experiment (Sec. V-B). SST plans through
// the door with the learned model, each executed many times in the kinematic simulator: how
// often executed plans succeed against what they predicted, and which side of the opening the
// robot, with its arm on the right, keeps to.

#include <iostream>
#include <memory>
#include <vector>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/experiment/door.hpp>
#include <lmp/experiment/start_noise.hpp>
#include <lmp/planner/plan_json.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/planner/sst.hpp>
#include <lmp/sim/diffdrive.hpp>
#include <lmp/viz/plan_picture.hpp>

#include "commands.hpp"
#include "runs.hpp"

namespace lmp::cli {

Command door_command() {
  Command c("experiment door",
            "The differential drive's door experiment (Sec. V-B): SST plans with the learned model\n"
            "through a door, each executed many times in the kinematic simulator from a noisy start,\n"
            "tracked with feedback and, on the same starts, replayed open loop; reports predicted\n"
            "against observed success of both and which side of the opening the plans keep to (the\n"
            "robot's arm is on its right).");
  c.option("map", "FILE.{png,npy}", "heightmap with the door", "maps/door.png")
      .option("resolution", "M", "metres per cell of the heightmap", "0.00625")
      .option("height-scale", "M", "PNG only: metres at the largest grey value", "0.2")
      .option("weights", "W.safetensors", "the diffdrive's network", "models/diffdrive.safetensors")
      .option("start", "x,y,theta", "start pose", "1.5,4,-1.5708")
      .option("goal", "x,y", "goal position", "4,2")
      .option("door", "x,y", "centre of the opening", "2.5,2.5")
      .option("plans", "N", "plans, one per seed", "10")
      .option("runs", "R", "executions of each plan", "20")
      .option("threads", "T", "plans made at once", "1")
      .option("seed", "N", "first seed", "0")
      .option("position-noise", "M", "start position noise of each run, +- metres", "0.002")
      .option("heading-noise", "RAD", "start heading noise of each run, +- radians", "0.0175")
      .required("out", "DIR", "directory for door.json and paths.png");
  budget_options(c, "per plan");
  return c;
}

int run_door(const Command& c) {
  using Setup = DiffDriveSetup;
  auto map = std::make_shared<const Heightmap>(read_map(c));
  auto net = std::make_shared<Setup::Net>();
  nn::load_weights(*net, c.text("weights"));
  const auto start = numbers(c, "start", 3, 3), goal = numbers(c, "goal", 2, 2), door = numbers(c, "door", 2, 2);
  for (const auto& [x, y] : {std::pair{start[0], start[1]}, std::pair{goal[0], goal[1]}}) {
    if (!map->contains(x, y)) c.fail("the start and the goal must lie on the map");
  }
  const std::size_t n = std::size_t(c.count("plans", 100'000)), runs = std::size_t(c.count("runs", 100'000));
  const int threads = int(c.count("threads", 256));
  const Budget budget = planning_budget(c);
  const std::uint64_t seed = c.seed("seed");
  const experiment::StartNoise noise = start_noise(c, false);
  const sim::DiffDriveSimulator simulator(*map);
  const Setup::Model model(net, map, Setup::geometry);
  const Setup::System system(Setup::Space(Box<double, 2>(map->origin(), map->origin() + map->extent()), Setup::heading_weight));
  std::vector<experiment::DoorTrial> trials(n), open_loop(n);  // closed-loop runs, and open-loop ones from the same starts
  ProgressBar bar("plans", n);
  parallel_for(n, threads, [] { return 0; }, [&](std::size_t i, int) {
    Sst<Setup::System, Setup::Model, EdgeCount> sst(system, model, {},
                                                    {.tau = Setup::tau, .seed = seed + i, .budget = budget});
    const auto plan = sst.solve({start[0], start[1], start[2]}, {{goal[0], goal[1], 0}, Setup::goal_tolerance});
    for (const Execution e : {Execution::closed_loop, Execution::open_loop}) {
      (e == Execution::closed_loop ? trials : open_loop)[i] = experiment::door_trial(plan, {door[0], door[1]}, runs, [&](std::size_t r) {
        Rng rng(derive_seed(seed, i * runs + r));
        return run_diffdrive(simulator, plan.states.front(), plan.controls, e, noise, rng).success();
      });
    }
  }, [&](std::size_t) { bar.add(1); });
  bar.finish();

  const experiment::DoorReport report = experiment::summarise(trials), open_report = experiment::summarise(open_loop);
  nlohmann::json plans = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i) {
    const experiment::DoorTrial& t = trials[i];
    nlohmann::json j{{"seed", seed + i}, {"solved", t.solved}};
    if (t.solved) {
      j["predicted_success"] = t.predicted;
      j["observed_success"] = t.observed();
      j["observed_success_open_loop"] = open_loop[i].observed();
      if (t.left_offset) j["left_offset_at_door"] = *t.left_offset;
    }
    plans.push_back(j);
  }
  const std::filesystem::path dir = c.text("out");
  std::filesystem::create_directories(dir);
  nlohmann::json summary{{"map", c.text("map")},
                         {"weights", c.text("weights")},
                         {"plans", n},
                         {"runs_per_plan", runs},
                         {"solved", report.solved},
                         {"mean_predicted_success", report.mean_predicted},
                         {"position_noise", noise.position},
                         {"heading_noise", noise.heading},
                         {"observed_success", report.observed},
                         {"observed_success_open_loop", open_report.observed},
                         {"plans_through_the_door", report.through_door},
                         {"plans_left_of_centre", report.left_of_centre},
                         {"trials", plans}};
  summary.update(budget_json(budget));
  write_json(dir / "door.json", summary);
  write_png(dir / "paths.png", experiment::door_picture(trials, *map));
  std::cout << report.solved << " of " << n << " plans solved; predicted success " << report.mean_predicted
            << ", observed " << report.observed << " tracked with feedback, " << open_report.observed
            << " replayed open loop, over " << runs << " runs each; " << report.left_of_centre << " of "
            << report.through_door << " plans pass the door left of its centre (the arm is on the right)\nwrote "
            << dir.string() << "/{door.json,paths.png}\n";
  return 0;
}

}  // namespace lmp::cli
