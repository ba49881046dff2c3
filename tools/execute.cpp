// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// lmp execute: runs a plan in its setup's simulator.

#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/experiment/pairs.hpp>
#include <lmp/experiment/paths.hpp>
#include <lmp/experiment/report_json.hpp>
#include <lmp/experiment/start_noise.hpp>
#include <lmp/model/geometric_json.hpp>
#include <lmp/model/geometric_model.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/planner/plan_json.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/random.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/sim/diffdrive.hpp>
#include <lmp/sim/execution.hpp>
#include <lmp/terrain/heightmap_io.hpp>
#ifdef LMP_HAVE_MUJOCO
#include <lmp/sim/rover.hpp>
#endif

#include "commands.hpp"
#include "progress.hpp"
#include "runs.hpp"

namespace lmp::cli {
Command execute_command() {
  Command c("execute", "Runs a plan (lmp plan) in its setup's simulator and records, per motion, success,\n"
                       "failure reason, duration and end pose: the rover (MuJoCo) drives to each waypoint\n"
                       "in turn from the plan's start; the diffdrive tracks the plan's trajectory with a\n"
                       "feedback controller (or replays its controls open loop). Each run\n"
                       "starts from the plan's start moved by a little noise, so several runs measure the\n"
                       "plan's empirical success rate.");
  c.required("plan", "PLAN.json", "plan to run (lmp plan)")
      .required("map", "FILE.{png,npy}", "heightmap the plan was made on")
      .required("resolution", "M", "metres per cell of the heightmap")
      .option("height-scale", "M", "PNG only: metres at the largest grey value", "1")
      .option("runs", "N", "runs of the plan", "1")
      .option("execution", "closed-loop|open-loop", "diffdrive: track the plan with feedback, or replay its controls", "closed-loop")
      .option("seed", "N", "random seed of the start noise", "0")
      .option("position-noise", "M", "start position noise, +- metres (default: 0.02 rover, 0.002 diffdrive)")
      .option("heading-noise", "RAD", "start heading noise, +- radians (default: 0.035 rover, 0.0175 diffdrive)")
      .required("out", "RUN.json", "runs to write");
  return c;
}

int run_execute(const Command& c) {
  const PlanFile plan = read_plan_json(c.text("plan"));
  if (!plan.solved || plan.edges.empty()) c.fail(c.text("plan") + " holds no path to run (the planner found none)");
  if (plan.setup != "rover" && plan.setup != "rover-se2" && plan.setup != "diffdrive") {
    c.fail(c.text("plan") + " is a plan of the " + plan.setup + " robot; lmp execute runs rover, rover-se2 and diffdrive plans");
  }
  const bool rover = plan.setup != "diffdrive";
  if (plan.state_fields != pose_fields().names) c.fail(c.text("plan") + ": " + plan.setup + " states must be x, y, theta");
  std::vector<Pose2<double>> states;
  for (const auto& s : plan.states) states.push_back({s[0], s[1], s[2]});
  std::vector<Twist> controls;
  if (!rover) {
    if (plan.control_fields != twist_fields().names) c.fail(c.text("plan") + ": a diffdrive plan needs its controls v, omega");
    for (const auto& e : plan.edges) controls.push_back({e.control[0], e.control[1]});
  }
  const Heightmap map = read_map(c);
  for (const auto& q : states) {
    if (!map.contains(q.x, q.y)) {
      c.fail("the plan leaves the map " + c.text("map") + " at (" + std::to_string(q.x) + ", " + std::to_string(q.y) +
             "): was it made on another map or resolution?");
    }
  }
  const std::size_t runs = std::size_t(c.count("runs", 1'000'000));
  const Execution execution = execution_of(c);
  const experiment::StartNoise noise = start_noise(c, rover);
  const std::uint64_t seed = c.seed("seed");
  double predicted = 1;
  for (const auto& e : plan.edges) predicted *= e.p_success;
  nlohmann::json all = nlohmann::json::array();
  std::size_t successes = 0;
  ProgressBar bar("runs", runs);
  std::optional<sim::DiffDriveSimulator> diffdrive;
  if (!rover) diffdrive.emplace(map);
#ifdef LMP_HAVE_MUJOCO
  std::unique_ptr<sim::RoverSimulator> mujoco;
  if (rover) mujoco = std::make_unique<sim::RoverSimulator>(map, rover_parameters(plan.setup));
#else
  if (rover) no_mujoco(c);
#endif
  for (std::size_t r = 0; r < runs; ++r) {
    Rng rng(derive_seed(seed, r));
    sim::PlanRun run;
#ifdef LMP_HAVE_MUJOCO
    if (rover) run = run_rover(*mujoco, states, noise, rng);
#endif
    if (!rover) run = run_diffdrive(*diffdrive, states.front(), controls, execution, noise, rng);
    successes += run.success();
    all.push_back(experiment::run_json(run, sim::failure_names));
    bar.add(1);
  }
  bar.finish();
  const double rate = double(successes) / double(runs);
  write_json(c.text("out"), {{"plan", c.text("plan")},
                             {"setup", plan.setup},
                             {"map", c.text("map")},
                             {"seed", seed},
                             {"execution", rover ? "waypoints" : execution == Execution::closed_loop ? "closed-loop" : "open-loop"},
                             {"position_noise", noise.position},
                             {"heading_noise", noise.heading},
                             {"predicted_success", predicted},
                             {"success_rate", rate},
                             {"runs", all}});
  std::cout << successes << " of " << runs << " runs succeeded (" << 100 * rate << "%); the plan predicted "
            << 100 * predicted << "%\nwrote " << c.text("out") << "\n";
  return 0;
}

}  // namespace lmp::cli
