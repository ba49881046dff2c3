// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// lmp execute: runs a plan in its setup's simulator; lmp experiment paths: the paper's path
// experiments (random start/goal pairs planned, executed, and the sub-path analysis).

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
namespace {

#ifdef LMP_HAVE_MUJOCO
sim::PlanRun run_rover(sim::RoverSimulator& simulator, std::vector<Pose2<double>> states,
                       const experiment::StartNoise& noise, Rng& rng) {
  states.front() = experiment::jittered(states.front(), noise, rng);
  return sim::execute_waypoints(simulator, states);
}
#endif

sim::PlanRun run_diffdrive(const sim::DiffDriveSimulator& simulator, const std::vector<Pose2<double>>& states,
                           const std::vector<Twist>& controls, const experiment::StartNoise& noise, Rng& rng) {
  return sim::execute_controls(simulator, experiment::jittered(states.front(), noise, rng), controls,
                               UnicycleLimits{}.duration);
}

#ifndef LMP_HAVE_MUJOCO
[[noreturn]] void no_mujoco(const Command& c) {
  c.fail("this lmp was built without MuJoCo, which the rover needs: run scripts/setup, then build again");
}
#endif

}  // namespace

Command execute_command() {
  Command c("execute", "Runs a plan (lmp plan) in its setup's simulator and records, per motion, success,\n"
                       "failure reason, duration and end pose: the rover (MuJoCo) drives to each waypoint\n"
                       "in turn from the plan's start; the diffdrive replays the plan's controls. Each run\n"
                       "starts from the plan's start moved by a little noise, so several runs measure the\n"
                       "plan's empirical success rate.");
  c.required("plan", "PLAN.json", "plan to run (lmp plan)")
      .required("map", "FILE.{png,npy}", "heightmap the plan was made on")
      .required("resolution", "M", "metres per cell of the heightmap")
      .option("height-scale", "M", "PNG only: metres at the largest grey value", "1")
      .option("runs", "N", "runs of the plan", "1")
      .option("seed", "N", "random seed of the start noise", "0")
      .option("position-noise", "M", "start position noise, +- metres (default: 0.02 rover, 0.002 diffdrive)")
      .option("heading-noise", "RAD", "start heading noise, +- radians (default: 0.035 rover, 0.0175 diffdrive)")
      .required("out", "RUN.json", "runs to write");
  return c;
}

int run_execute(const Command& c) {
  const PlanFile plan = read_plan_json(c.text("plan"));
  if (!plan.solved || plan.edges.empty()) c.fail(c.text("plan") + " holds no path to run (the planner found none)");
  if (plan.setup != "rover" && plan.setup != "diffdrive") {
    c.fail(c.text("plan") + " is a plan of the " + plan.setup + " robot; lmp execute runs rover and diffdrive plans");
  }
  const bool rover = plan.setup == "rover";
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
  if (rover) mujoco = std::make_unique<sim::RoverSimulator>(map);
#else
  if (rover) no_mujoco(c);
#endif
  for (std::size_t r = 0; r < runs; ++r) {
    Rng rng(derive_seed(seed, r));
    sim::PlanRun run;
#ifdef LMP_HAVE_MUJOCO
    if (rover) run = run_rover(*mujoco, states, noise, rng);
#endif
    if (!rover) run = run_diffdrive(*diffdrive, states, controls, noise, rng);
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
                             {"position_noise", noise.position},
                             {"heading_noise", noise.heading},
                             {"predicted_success", predicted},
                             {"success_rate", rate},
                             {"runs", all}});
  std::cout << successes << " of " << runs << " runs succeeded (" << 100 * rate << "%); the plan predicted "
            << 100 * predicted << "%\nwrote " << c.text("out") << "\n";
  return 0;
}

// ---------------------------------------------------------------------------------------------
// lmp experiment paths

namespace {

#ifdef LMP_HAVE_MUJOCO
// The mask from --mask, within the rover's margin.
experiment::Mask read_mask(const Command& c, const Heightmap& map) {
  const experiment::Mask inside = experiment::inside_margin(map, RoverSetup::map_margin);
  if (!c.is_set("mask")) return inside;
  return experiment::restricted(inside, read_png(c.text("mask")), "--mask " + c.text("mask"));
}

// The report as JSON, its pictures written into `dir` with names starting `prefix`.
nlohmann::json write_report(const std::vector<experiment::PathTrial>& trials, const Heightmap& map,
                            const std::filesystem::path& dir, const std::string& prefix, const std::string& name) {
  const experiment::PathReport r = experiment::analyse(trials);
  const auto pictures = experiment::path_pictures(r, trials, map);
  write_png(dir / (prefix + "subpath-calibration.png"), pictures.calibration);
  if (pictures.durations) write_png(dir / (prefix + "subpath-duration.png"), *pictures.durations);
  write_png(dir / (prefix + "paths.png"), pictures.paths);
  const nlohmann::json j = experiment::report_json(r, trials, sim::failure_names);
  const auto& t = j["table_1"];
  std::cout << name << ": " << r.solved << " of " << r.trials << " pairs solved, executed success "
            << 100 * r.executed_success_rate() << "%; AUC motions " << t["motions"]["auc"] << " (" << r.motions.count
            << "), paths " << t["paths"]["auc"] << " (" << r.paths.count << "), sub-paths " << t["sub_paths"]["auc"] << " ("
            << r.sub_paths.count << "); sub-path ECE " << r.sub_path_ece << ", worst gap in bins of >= 50: "
            << r.sub_path_worst_gap << "\n";
  return j;
}

// Plans from start to goal with `model` (RRT*, survival risk, the rover's tau and range) and,
// when it finds a path, drives it in the simulator from a start moved by `noise`.
template <class Model>
experiment::PathTrial plan_and_run(const Model& model, const Heightmap& map, sim::RoverSimulator& simulator,
                       const Eigen::Vector2d& start, const Eigen::Vector2d& goal, double heading, const Budget& budget,
                       std::uint64_t seed, Rng noise) {
  using Setup = RoverSetup;
  RrtStar<Setup::Space, Model, SurvivalRisk> planner(Setup::Space(rover_planning_box(map)), model, {},
      {.range = Setup::range, .tau = Setup::tau, .seed = seed, .budget = budget});
  return experiment::path_trial(planner.solve(start, {goal, Setup::goal_tolerance}), [&](const auto& plan) {
    std::vector<Pose2<double>> states;
    for (const auto& p : plan.states) states.push_back({p.x(), p.y(), heading});
    return run_rover(simulator, states, experiment::rover_start_noise, noise);
  });
}
#endif

}  // namespace

Command experiment_command() {
  Command c("experiment paths",
            "The paper's path experiment (Sec. V-A): random start/goal pairs inside a mask, each\n"
            "planned with RRT* (survival risk, tau 0.5, range 0.45 m, heading fixed towards the goal)\n"
            "and executed in MuJoCo; reports Table I (counts and AUC of single motions, paths and\n"
            "sub-paths), the executed success rate, the sub-path calibration and the predicted vs\n"
            "measured durations (3 s bins), as JSON and PNG.");
  c.required("setup", "rover", "robot and model setup (rover)")
      .required("map", "FILE.{png,npy}", "heightmap")
      .required("resolution", "M", "metres per cell of the heightmap")
      .option("height-scale", "M", "PNG only: metres at the largest grey value", "1")
      .option("mask", "FILE.png", "starts and goals where non-zero, the map's size (default: all but 0.7 m)")
      .option("weights", "W.safetensors", "the rover's network", "models/rover.safetensors")
      .option("baseline", "MODEL.json", "also plan and run every pair with this geometric baseline (lmp baseline)")
      .option("pairs", "N", "start/goal pairs", "100")
      .option("min-distance", "M", "least distance between start and goal", "3")
      .option("time", "S", "planning time per pair, seconds (none with --iterations alone)", "10")
      .option("iterations", "N", "planning iterations per pair (default: none; alone: reproducible plans)")
      .option("threads", "T", "pairs planned and executed at once", "1")
      .option("seed", "N", "random seed of the pairs and planners", "0")
      .required("out", "DIR", "directory for experiment.json and the pictures");
  return c;
}

int run_experiment(const Command& c) {
  if (c.text("setup") != "rover") c.fail("--setup must be rover (the differential drive has lmp experiment door)");
#ifndef LMP_HAVE_MUJOCO
  no_mujoco(c);
#else
  using Setup = RoverSetup;
  auto map = std::make_shared<const Heightmap>(read_map(c));
  const auto allowed = read_mask(c, *map);
  auto net = std::make_shared<Setup::Net>();
  nn::load_weights(*net, c.text("weights"));
  std::optional<GeometricParameters> baseline;
  std::shared_ptr<const TraversabilityMaps> traversability;
  if (c.is_set("baseline")) {
    baseline = read_geometric_parameters(c.text("baseline"));
    traversability = std::make_shared<const TraversabilityMaps>(*map, baseline->footprint_radius);
  }
  const std::size_t n = std::size_t(c.count("pairs", 1'000'000));
  const int threads = int(c.count("threads", 256));
  const Budget budget = planning_budget(c);
  const std::uint64_t seed = c.seed("seed");
  Rng rng(seed);
  const auto pairs = experiment::random_pairs(*map, allowed, n, c.positive("min-distance"), rng);
  std::vector<experiment::PathTrial> cnn(n), geometric(n);
  ProgressBar bar("pairs", n);
  parallel_for(n, threads, [&] { return std::make_unique<sim::RoverSimulator>(*map); },
               [&](std::size_t i, std::unique_ptr<sim::RoverSimulator>& simulator) {
                 const auto& [start, goal] = pairs[i];
                 const double heading = std::atan2(goal.y() - start.y(), goal.x() - start.x());  // facing the goal
                 const Rng noise(derive_seed(seed, i));  // the same start for both models
                 cnn[i] = plan_and_run(Setup::Model(net, map, Setup::geometry, {.heading = heading}), *map, *simulator,
                                       start, goal, heading, budget, seed + i, noise);
                 if (baseline) {
                   geometric[i] = plan_and_run(GeometricModel(traversability, *baseline, heading), *map, *simulator,
                                               start, goal, heading, budget, seed + i, noise);
                 }
               },
               [&](std::size_t) { bar.add(1); });
  bar.finish();

  const std::filesystem::path dir = c.text("out");
  std::filesystem::create_directories(dir);
  nlohmann::json pair_list = nlohmann::json::array();
  for (const auto& [a, b] : pairs) pair_list.push_back({{"start", {a.x(), a.y()}}, {"goal", {b.x(), b.y()}}});
  nlohmann::json report{{"setup", "rover"},
                        {"map", c.text("map")},
                        {"weights", c.text("weights")},
                        {"pairs", n},
                        {"planning_seconds", budget.max_wall_seconds},
                        {"planning_iterations", budget_iterations_json(budget)},
                        {"seed", seed},
                        {"start_goal_pairs", pair_list},
                        {"cnn", write_report(cnn, *map, dir, "", "CNN")}};
  if (baseline) {
    report["baseline_parameters"] = c.text("baseline");
    report["geometric"] = write_report(geometric, *map, dir, "geometric-", "geometric baseline");
  }
  write_json(dir / "experiment.json", report);
  std::cout << "wrote " << dir.string() << "/experiment.json and the pictures\n";
  return 0;
#endif
}

}  // namespace lmp::cli
