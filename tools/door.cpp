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
namespace {

struct DoorTrial {
  bool solved = false;
  double predicted = 0;    ///< product of the path's p
  std::size_t successes = 0;
  bool crosses = false;
  double left_offset = 0;  ///< the robot's centre from the opening's centre, towards its left (m)
  std::vector<Pose2<double>> states;
};

// Where the path crosses the line y = door_y, interpolated along the chord of the edge.
bool crossing(const std::vector<Pose2<double>>& states, double door_x, double door_y, double& left_offset) {
  for (std::size_t k = 0; k + 1 < states.size(); ++k) {
    const auto &a = states[k], &b = states[k + 1];
    if ((a.y - door_y) * (b.y - door_y) > 0 || a.y == b.y) continue;
    const double t = (door_y - a.y) / (b.y - a.y);
    // The robot's own left (it may pass backwards): (x - door_x, 0) . (-sin theta, cos theta).
    const double x = a.x + t * (b.x - a.x), heading = a.theta + t * angle_difference(a.theta, b.theta);
    left_offset = -(x - door_x) * std::sin(heading);
    return true;
  }
  return false;
}

}  // namespace

Command door_command() {
  Command c("experiment door",
            "The differential drive's door experiment (Sec. V-B): SST plans with the learned model\n"
            "through a door, each executed many times in the kinematic simulator from a noisy start;\n"
            "reports predicted against observed success and which side of the opening the plans\n"
            "keep to (the robot's arm is on its right).");
  c.option("map", "FILE.{png,npy}", "heightmap with the door", "maps/door.png")
      .option("resolution", "M", "metres per cell of the heightmap", "0.00625")
      .option("height-scale", "M", "PNG only: metres at the largest grey value", "0.2")
      .option("weights", "W.safetensors", "the diffdrive's network", "models/diffdrive.safetensors")
      .option("start", "x,y,theta", "start pose", "1.5,4,-1.5708")
      .option("goal", "x,y", "goal position", "4,2")
      .option("door", "x,y", "centre of the opening", "2.5,2.5")
      .option("plans", "N", "plans, one per seed", "10")
      .option("runs", "R", "executions of each plan", "20")
      .option("time", "S", "planning time per plan, seconds (none with --iterations alone)", "10")
      .option("iterations", "N", "planning iterations per plan (default: none; alone: reproducible plans)")
      .option("threads", "T", "plans made at once", "1")
      .option("seed", "N", "first seed", "0")
      .option("position-noise", "M", "start position noise of each run, +- metres", "0.002")
      .option("heading-noise", "RAD", "start heading noise of each run, +- radians", "0.0175")
      .required("out", "DIR", "directory for door.json and paths.png");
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
  const StartNoise noise = start_noise(c, false);
  const sim::DiffDriveSimulator simulator(*map);
  const Setup::Model model(net, map, Setup::geometry);
  const Setup::System system(Setup::Space(Box<double, 2>(map->origin(), map->origin() + map->extent()), Setup::heading_weight));
  std::vector<DoorTrial> trials(n);
  ProgressBar bar("plans", n);
  parallel_for(n, threads, [] { return 0; }, [&](std::size_t i, int) {
    Sst<Setup::System, Setup::Model, EdgeCount> sst(system, model, {},
                                                    {.tau = Setup::tau, .seed = seed + i, .budget = budget});
    const auto plan = sst.solve({start[0], start[1], start[2]}, {{goal[0], goal[1], 0}, Setup::goal_tolerance});
    DoorTrial& t = trials[i];
    t.solved = plan.solved;
    if (!plan.solved) return;
    t.predicted = plan.success_probability();
    t.states = plan.states;
    t.crosses = crossing(plan.states, door[0], door[1], t.left_offset);
    for (std::size_t r = 0; r < runs; ++r) {
      Rng rng(derive_seed(seed, i * runs + r));
      t.successes += sim::execute_controls(simulator, jittered(plan.states.front(), noise, rng), plan.controls,
                                           UnicycleLimits{}.duration)
                         .success();
    }
  }, [&](std::size_t) { bar.add(1); });
  bar.finish();

  nlohmann::json plans = nlohmann::json::array();
  std::size_t solved = 0, crossing_left = 0, crossing = 0, successes = 0;
  double predicted = 0;
  MapCanvas canvas(*map, hillshade(*map));
  for (std::size_t i = 0; i < n; ++i) {
    const DoorTrial& t = trials[i];
    nlohmann::json j{{"seed", seed + i}, {"solved", t.solved}};
    if (t.solved) {
      ++solved;
      predicted += t.predicted;
      successes += t.successes;
      j["predicted_success"] = t.predicted;
      j["observed_success"] = double(t.successes) / double(runs);
      if (t.crosses) {
        ++crossing;
        crossing_left += t.left_offset > 0;
        j["left_offset_at_door"] = t.left_offset;
      }
      const double observed = double(t.successes) / double(runs);
      for (std::size_t k = 0; k + 1 < t.states.size(); ++k) {
        canvas.line(t.states[k].position(), t.states[k + 1].position(), probability_colour(observed), 2, 0.8);
      }
    }
    plans.push_back(j);
  }
  const double mean_predicted = solved ? predicted / double(solved) : 0;
  const double observed = solved ? double(successes) / double(solved * runs) : 0;
  const std::filesystem::path dir = c.text("out");
  std::filesystem::create_directories(dir);
  write_json(dir / "door.json", {{"map", c.text("map")},
                                 {"weights", c.text("weights")},
                                 {"plans", n},
                                 {"runs_per_plan", runs},
                                 {"planning_seconds", budget.max_wall_seconds},
                                 {"planning_iterations", budget_iterations_json(budget)},
                                 {"solved", solved},
                                 {"mean_predicted_success", mean_predicted},
                                 {"observed_success", observed},
                                 {"plans_through_the_door", crossing},
                                 {"plans_left_of_centre", crossing_left},
                                 {"trials", plans}});
  write_png(dir / "paths.png", canvas.image());
  std::cout << solved << " of " << n << " plans solved; predicted success " << mean_predicted << ", observed "
            << observed << " over " << runs << " runs each; " << crossing_left << " of " << crossing
            << " plans pass the door left of its centre (the arm is on the right)\nwrote " << dir.string()
            << "/{door.json,paths.png}\n";
  return 0;
}

}  // namespace lmp::cli
