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
#include <lmp/eval/metrics.hpp>
#include <lmp/eval/subpaths.hpp>
#include <lmp/model/geometric_json.hpp>
#include <lmp/planner/plan_json.hpp>
#include <lmp/model/geometric_model.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/random.hpp>
#include <lmp/sim/diffdrive.hpp>
#include <lmp/sim/execution.hpp>
#include <lmp/terrain/heightmap_io.hpp>
#include <lmp/viz/eval_plots.hpp>
#include <lmp/viz/plan_picture.hpp>
#ifdef LMP_HAVE_MUJOCO
#include <lmp/sim/rover.hpp>
#endif

#include "commands.hpp"
#include "progress.hpp"
#include "runs.hpp"

namespace lmp::cli {
namespace {

#ifdef LMP_HAVE_MUJOCO
sim::PlanRun run_rover(sim::RoverSimulator& simulator, std::vector<Pose2<double>> states, const StartNoise& noise,
                       Rng& rng) {
  states.front() = jittered(states.front(), noise, rng);
  return sim::execute_waypoints(simulator, states);
}
#endif

sim::PlanRun run_diffdrive(const sim::DiffDriveSimulator& simulator, const PlanFile& plan, const StartNoise& noise,
                           Rng& rng) {
  std::vector<Twist> controls;
  for (const auto& e : plan.edges) controls.push_back(*e.control);
  return sim::execute_controls(simulator, jittered(plan.states.front(), noise, rng), controls, UnicycleLimits{}.duration);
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
  const bool rover = plan.setup == "rover";
  const Heightmap map = read_map(c);
  for (const auto& q : plan.states) {
    if (!map.contains(q.x, q.y)) {
      c.fail("the plan leaves the map " + c.text("map") + " at (" + std::to_string(q.x) + ", " + std::to_string(q.y) +
             "): was it made on another map or resolution?");
    }
  }
  const std::size_t runs = std::size_t(c.count("runs", 1'000'000));
  const StartNoise noise = start_noise(c, rover);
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
    if (rover) run = run_rover(*mujoco, plan.states, noise, rng);
#endif
    if (!rover) run = run_diffdrive(*diffdrive, plan, noise, rng);
    successes += run.success();
    all.push_back(run_json(run));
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

// One model's path for one start/goal pair, and its execution.
struct PathTrial {
  bool solved = false;
  std::vector<Eigen::Vector2d> path;
  std::vector<double> predicted_success, predicted_duration;
  sim::PlanRun run;
};

// Start/goal pairs inside the mask, at least `min_distance` apart, drawn from the seed.
std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> random_pairs(const Heightmap& map, const std::vector<bool>& allowed,
                                                                       std::size_t n, double min_distance, Rng& rng) {
  std::vector<Eigen::Vector2d> cells;
  for (Eigen::Index r = 0; r < map.rows(); ++r) {
    for (Eigen::Index col = 0; col < map.cols(); ++col) {
      if (allowed[std::size_t(r * map.cols() + col)]) {
        cells.push_back(map.origin() + map.resolution() * Eigen::Vector2d(double(col) + 0.5, double(r) + 0.5));
      }
    }
  }
  if (cells.empty()) throw Error("experiment: the mask allows no start or goal");
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> pairs;
  for (int attempt = 0; pairs.size() < n; ++attempt) {
    if (attempt > 1000 * int(n) + 1000) {
      throw Error("experiment: no start/goal pairs " + std::to_string(min_distance) + " m apart inside the mask");
    }
    const auto& a = cells[uniform_index(rng, cells.size())];
    const auto& b = cells[uniform_index(rng, cells.size())];
    if ((a - b).norm() >= min_distance) pairs.emplace_back(a, b);
  }
  return pairs;
}

// The mask as one flag per map cell (row 0 = smallest y, as the heightmap): a PNG of the map's
// size whose non-zero pixels allow starts and goals; never within the rover's map margin.
std::vector<bool> read_mask(const Command& c, const Heightmap& map) {
  std::vector<bool> allowed(std::size_t(map.rows() * map.cols()));
  const Box<double, 2> inside = rover_planning_box(map);
  for (Eigen::Index r = 0; r < map.rows(); ++r) {
    for (Eigen::Index col = 0; col < map.cols(); ++col) {
      const Eigen::Vector2d p = map.origin() + map.resolution() * Eigen::Vector2d(double(col) + 0.5, double(r) + 0.5);
      allowed[std::size_t(r * map.cols() + col)] = inside.contains(p);
    }
  }
  if (!c.is_set("mask")) return allowed;
  const Image mask = read_png(c.text("mask"));
  if (mask.width != map.cols() || mask.height != map.rows()) {
    c.fail("--mask " + c.text("mask") + " is " + std::to_string(mask.width) + " x " + std::to_string(mask.height) +
           " pixels, the map " + std::to_string(map.cols()) + " x " + std::to_string(map.rows()) + " cells: they must match");
  }
  for (Eigen::Index r = 0; r < map.rows(); ++r) {
    for (Eigen::Index col = 0; col < map.cols(); ++col) {
      const std::size_t pixel = (std::size_t(map.rows() - 1 - r) * std::size_t(mask.width) + std::size_t(col)) *
                                std::size_t(mask.channels);  // image rows run top down
      allowed[std::size_t(r * map.cols() + col)] = allowed[std::size_t(r * map.cols() + col)] && mask.samples[pixel] != 0;
    }
  }
  return allowed;
}

// AUC, or null when one outcome is missing.
nlohmann::json auc_or_null(const std::vector<double>& scores, const std::vector<bool>& labels) {
  std::size_t positives = 0;
  for (const bool l : labels) positives += l;
  if (positives == 0 || positives == labels.size()) return nullptr;
  return roc_auc(scores, labels);
}


// Table I, the executed success and the sub-path figures of one model's trials, as JSON;
// writes the pictures into `dir` with names starting `prefix`.
nlohmann::json analyse(const std::vector<PathTrial>& trials, const Heightmap& map, const std::filesystem::path& dir,
                       const std::string& prefix) {
  std::vector<double> motion_p, path_p, sub_p, sub_predicted_duration, sub_duration;
  std::vector<bool> motion_ok, path_ok, sub_ok;
  std::size_t solved = 0, succeeded = 0;
  nlohmann::json paths = nlohmann::json::array();
  for (const auto& t : trials) {
    nlohmann::json j{{"solved", t.solved}};
    if (t.solved) {
      ++solved;
      succeeded += t.run.success();
      double p = 1;
      for (const double e : t.predicted_success) p *= e;
      path_p.push_back(p);
      path_ok.push_back(t.run.success());
      std::vector<bool> ran_ok;
      std::vector<double> ran_duration;
      for (std::size_t k = 0; k < t.run.segments.size(); ++k) {
        motion_p.push_back(t.predicted_success[k]);
        motion_ok.push_back(t.run.segments[k].success);
        ran_ok.push_back(t.run.segments[k].success);
        ran_duration.push_back(t.run.segments[k].duration);
      }
      for (const auto& s : sub_paths(t.predicted_success, t.predicted_duration, ran_ok, ran_duration)) {
        sub_p.push_back(s.predicted_success);
        sub_ok.push_back(s.success);
        if (s.success) sub_predicted_duration.push_back(s.predicted_duration), sub_duration.push_back(s.duration);
      }
      nlohmann::json path = nlohmann::json::array();
      for (const auto& q : t.path) path.push_back({q.x(), q.y()});
      j["path"] = path;
      j["predicted_success"] = p;
      j["run"] = run_json(t.run);
    }
    paths.push_back(j);
  }
  const auto table = calibration(sub_p, sub_ok, 20);
  double worst_gap = 0;  // in bins of >= 50 sub-paths
  for (const auto& b : table) {
    if (b.count >= 50) worst_gap = std::max(worst_gap, std::abs(b.observed - b.mean_predicted));
  }
  const auto row = [](const std::vector<double>& p, const std::vector<bool>& ok) {
    std::size_t positives = 0;
    for (const bool l : ok) positives += l;
    return nlohmann::json{{"count", ok.size()}, {"successes", positives}, {"auc", auc_or_null(p, ok)}};
  };
  double executed_time = 0;
  for (const auto& t : trials) {
    if (t.solved && t.run.success()) executed_time += t.run.duration();
  }
  write_png(dir / (prefix + "subpath-calibration.png"), calibration_picture(table));
  if (!sub_duration.empty()) {
    write_png(dir / (prefix + "subpath-duration.png"),
              regression_picture(sub_predicted_duration, sub_duration, 3.0, "SUB-PATH DURATION (S)"));
  }
  MapCanvas canvas(map, hillshade(map));  // every path, green if its run succeeded, red if not
  for (const auto& t : trials) {
    for (std::size_t k = 0; k + 1 < t.path.size(); ++k) {
      canvas.line(t.path[k], t.path[k + 1], probability_colour(t.run.success() ? 1 : 0), 2, 0.8);
    }
  }
  write_png(dir / (prefix + "paths.png"), canvas.image());
  return {{"solved", solved},
          {"executed_success_rate", solved ? double(succeeded) / double(solved) : 0.0},
          {"mean_duration_of_successful_paths", succeeded ? executed_time / double(succeeded) : 0.0},
          {"table_1", {{"motions", row(motion_p, motion_ok)}, {"paths", row(path_p, path_ok)}, {"sub_paths", row(sub_p, sub_ok)}}},
          {"sub_path_calibration", calibration_json(table)},
          {"sub_path_ece", expected_calibration_error(table)},
          {"sub_path_worst_gap_in_bins_of_50", worst_gap},
          {"sub_path_durations", regression_json(binned_regression(sub_predicted_duration, sub_duration, 3.0))},
          {"paths", paths}};
}

void print_summary(const std::string& name, const nlohmann::json& r, std::size_t pairs) {
  const auto& t = r["table_1"];
  std::cout << name << ": " << r["solved"] << " of " << pairs << " pairs solved, executed success "
            << 100 * r["executed_success_rate"].get<double>() << "%; AUC motions " << t["motions"]["auc"] << " ("
            << t["motions"]["count"] << "), paths " << t["paths"]["auc"] << " (" << t["paths"]["count"] << "), sub-paths "
            << t["sub_paths"]["auc"] << " (" << t["sub_paths"]["count"] << "); sub-path ECE " << r["sub_path_ece"]
            << ", worst gap in bins of >= 50: " << r["sub_path_worst_gap_in_bins_of_50"] << "\n";
}

#ifdef LMP_HAVE_MUJOCO
// Plans from start to goal with `model` (RRT*, survival risk, the rover's tau and range) and,
// when it finds a path, drives it in the simulator from a start moved by `noise`.
template <class Model>
PathTrial plan_and_run(const Model& model, const Heightmap& map, sim::RoverSimulator& simulator,
                       const Eigen::Vector2d& start, const Eigen::Vector2d& goal, double heading, const Budget& budget,
                       std::uint64_t seed, Rng noise) {
  using Setup = RoverSetup;
  RrtStar<Setup::Space, Model, SurvivalRisk> planner(Setup::Space(rover_planning_box(map)), model, {},
      {.range = Setup::range, .tau = Setup::tau, .seed = seed, .budget = budget});
  const auto plan = planner.solve(start, {goal, Setup::goal_tolerance});
  PathTrial t;
  t.solved = plan.solved;
  if (!plan.solved) return t;
  t.path = plan.states;
  for (const auto& e : plan.estimates) t.predicted_success.push_back(e.success), t.predicted_duration.push_back(e.duration);
  std::vector<Pose2<double>> states;
  for (const auto& p : plan.states) states.push_back({p.x(), p.y(), heading});
  t.run = run_rover(simulator, states, {0.02, 0.035}, noise);
  return t;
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
  const auto pairs = random_pairs(*map, allowed, n, c.positive("min-distance"), rng);
  std::vector<PathTrial> cnn(n), geometric(n);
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
                        {"cnn", analyse(cnn, *map, dir, "")}};
  print_summary("CNN", report["cnn"], n);
  if (baseline) {
    report["baseline_parameters"] = c.text("baseline");
    report["geometric"] = analyse(geometric, *map, dir, "geometric-");
    print_summary("geometric baseline", report["geometric"], n);
  }
  write_json(dir / "experiment.json", report);
  std::cout << "wrote " << dir.string() << "/experiment.json and the pictures\n";
  return 0;
#endif
}

}  // namespace lmp::cli
