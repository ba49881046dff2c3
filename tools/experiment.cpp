// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// lmp experiment paths: the paper's path experiment (random start/goal pairs planned, executed,
// and the sub-path analysis), resumable and sharded; lmp experiment merge: one report from the
// pairs of several shards; lmp experiment compare: two models on the same pairs, pair by pair.

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <lmp/experiment/pair_store.hpp>
#include <lmp/experiment/paired.hpp>
#include <lmp/experiment/pairs.hpp>
#include <lmp/experiment/paths.hpp>
#include <lmp/experiment/start_noise.hpp>
#include <lmp/model/geometric_json.hpp>
#include <lmp/model/geometric_model.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/planner/plan_json.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/random.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/sim/failure.hpp>

#include "commands.hpp"
#include "progress.hpp"
#include "runs.hpp"

#ifdef LMP_HAVE_MUJOCO
#include <lmp/experiment/spawn.hpp>
#endif

namespace lmp::cli {
namespace {

// The experiment's definition, as its pairs' directory and its report record it: everything that
// decides the pairs and their trials (not the threads or the shard).
nlohmann::json parameters_of(const Command& c, const Budget& budget) {
  const auto optional_text = [&](const char* name) { return c.is_set(name) ? nlohmann::json(c.text(name)) : nlohmann::json(nullptr); };
  nlohmann::json p{{"setup", c.text("setup")},
                   {"map", c.text("map")},
                   {"resolution", c.positive("resolution")},
                   {"height_scale", c.positive("height-scale")},
                   {"mask", optional_text("mask")},
                   {"weights", c.text("weights")},
                   {"baseline_parameters", optional_text("baseline")},
                   {"pairs", c.count("pairs", 1'000'000)},
                   {"min_distance", c.positive("min-distance")},
                   {"seed", c.seed("seed")}};
  p.update(budget_json(budget));
  if (c.is_set("steering")) p["steering"] = c.text("steering");  // only then: older runs resume
  if (const double w = duration_weight_of(c); w > 0) p["duration_weight"] = w;  // likewise
  // Runs from before the radius floor planned with RRT*'s shrinking radius: they resume with 0.
  if (const double r = min_radius_of(c, RoverSetup::range); r > 0) p["min_radius"] = r;
  return p;
}

// Stored parameters, checked for what the report needs. \throws lmp::Error naming `where`.
nlohmann::json checked_parameters(nlohmann::json p, const std::string& where) {
  const auto need = [&](const char* key, bool ok, const char* what) {
    if (!p.contains(key) || !ok) throw Error(where + ": \"" + key + "\" must be " + what);
  };
  need("setup", p.contains("setup") && (p["setup"] == RoverSetup::name || p["setup"] == RoverSe2Setup::name), "rover or rover-se2");
  need("map", p.contains("map") && p["map"].is_string(), "the heightmap's file name");
  for (const char* key : {"resolution", "height_scale"}) {
    need(key, p.contains(key) && p[key].is_number() && p[key].get<double>() > 0 && std::isfinite(p[key].get<double>()),
         "a positive number");
  }
  need("pairs", p.contains("pairs") && p["pairs"].is_number_unsigned() && p["pairs"].get<std::size_t>() >= 1 &&
                    p["pairs"].get<std::size_t>() <= 1'000'000,
       "a count of pairs");
  need("baseline_parameters", p.contains("baseline_parameters") && (p["baseline_parameters"].is_null() || p["baseline_parameters"].is_string()),
       "null or a file name");
  if (p.contains("min_radius")) {
    need("min_radius", p["min_radius"].is_number() && p["min_radius"].get<double>() > 0 && std::isfinite(p["min_radius"].get<double>()),
         "a positive number (absent: 0)");
  }
  if (p.contains("duration_weight")) {
    need("duration_weight", p["duration_weight"].is_number() && p["duration_weight"].get<double>() > 0 &&
                                p["duration_weight"].get<double>() <= RiskAndDuration::max_per_second, "a positive number up to 1e6 (absent: 0)");
  }
  return p;
}

Heightmap map_of(const nlohmann::json& parameters) {
  return read_heightmap(parameters["map"].get<std::string>(), {.resolution = parameters["resolution"].get<double>(),
                                                               .height_scale = parameters["height_scale"].get<double>()});
}

#ifdef LMP_HAVE_MUJOCO
// The mask from --mask, within the rover's margin.
experiment::Mask read_mask(const Command& c, const Heightmap& map) {
  const experiment::Mask inside = experiment::inside_margin(map, RoverSetup::map_margin);
  if (!c.is_set("mask")) return inside;
  return experiment::restricted(inside, read_png(c.text("mask")), "--mask " + c.text("mask"));
}

// Plans from start to goal with `model` (RRT*, `cost`, the rover's tau and range) and,
// when it finds a path, drives it in the simulator from a start moved by `noise`. Over positions
// (RoverSetup, the baseline) every state is planned at `heading`; over TravelHeadingSpace at the
// heading of travel. The simulator's controller is the experiment's (rover-se2: along the line),
// for the baseline too, so that both planners drive the same robot.
template <class Space, class Model>
experiment::PathTrial plan_and_run(const Model& model, const Heightmap& map, sim::RoverSimulator& simulator,
                                   const Eigen::Vector2d& start, const Eigen::Vector2d& goal, double heading,
                                   const Budget& budget, const RiskAndDuration& cost, double min_radius, std::uint64_t seed,
                                   Rng noise) {
  using State = typename Space::State;
  RrtStar<Space, Model, RiskAndDuration> planner(Space(rover_planning_box(map)), model, cost,
      {.range = RoverSetup::range, .tau = RoverSetup::tau, .min_radius = min_radius, .seed = seed, .budget = budget});
  const auto plan = planner.solve(rover_state<State>({start.x(), start.y(), heading}),
                                  {rover_state<State>({goal.x(), goal.y(), 0}), RoverSetup::goal_tolerance});
  return experiment::path_trial(plan, [&](const auto& p) {
    std::vector<Pose2<double>> states;
    for (const auto& q : p.states) states.push_back(rover_pose(q, heading));
    return run_rover(simulator, states, experiment::rover_start_noise, noise);
  });
}
#endif

// One model's report as JSON, its pictures written into `dir` with names starting `prefix`.
nlohmann::json model_report(const std::vector<experiment::PathTrial>& trials, const Heightmap& map,
                            const std::filesystem::path& dir, const std::string& prefix, const std::string& name) {
  const experiment::PathReport r = experiment::analyse(trials);
  const auto pictures = experiment::path_pictures(r, trials, map);
  write_png(dir / (prefix + "subpath-calibration.png"), pictures.calibration);
  if (pictures.durations) write_png(dir / (prefix + "subpath-duration.png"), *pictures.durations);
  write_png(dir / (prefix + "paths.png"), pictures.paths);
  const nlohmann::json j = experiment::report_json(r, trials, sim::failure_names);
  const auto& t = j["table_1"];
  std::cout << name << ": " << r.solved << " of " << r.trials << " pairs solved, executed success "
            << 100 * r.executed_success_rate() << "% (predicted " << 100 * r.mean_predicted_path_success
            << "%; failed motions: first " << r.first_motions.failures << " of " << r.first_motions.count
            << ", in between " << r.middle_motions.failures << " of " << r.middle_motions.count << ", last "
            << r.last_motions.failures << " of " << r.last_motions.count << "); AUC motions " << t["motions"]["auc"] << " (" << r.motions.count
            << "), paths " << t["paths"]["auc"] << " (" << r.paths.count << "), sub-paths " << t["sub_paths"]["auc"] << " ("
            << r.sub_paths.count << "); sub-path ECE " << r.sub_path_ece << ", worst gap in bins of >= 50: "
            << r.sub_path_worst_gap << "\n";
  return j;
}

// One side of a paired comparison: its key in the JSON and its name in the printed line.
struct Side {
  std::string key, name;
};

// How two models did on the pairs both solve, as JSON and as one printed line.
nlohmann::json both_solved_report(const experiment::PairedSuccess& s, const Side& first, const Side& second,
                                  const std::string& label_suffix) {
  std::cout << "on the " << s.pairs << " pairs both solve" << label_suffix << ": " << first.name << " succeeded "
            << s.first_succeeded << " times, " << second.name << " " << s.second_succeeded << " (" << first.name << " alone "
            << s.only_first << ", " << second.name << " alone " << s.only_second << "; sign test p = " << s.sign_test_p << ")\n";
  return {{"pairs", s.pairs},
          {first.key + "_succeeded", s.first_succeeded},
          {second.key + "_succeeded", s.second_succeeded},
          {"only_" + first.key, s.only_first},
          {"only_" + second.key, s.only_second},
          {"sign_test_p", s.sign_test_p}};
}

// Each model's report (experiment.json's "cnn" and "geometric") over `results`, their pictures
// written into `dir` with names starting `prefix`, and how the two compare on the pairs both
// solve ("both_solved").
void model_reports(nlohmann::json& report, const std::vector<experiment::PairResult>& results, bool baseline,
                   const Heightmap& map, const std::filesystem::path& dir, const std::string& prefix,
                   const std::string& label_suffix) {
  std::vector<experiment::PathTrial> cnn, geometric;
  for (const auto& r : results) {
    cnn.push_back(r.trials.at("cnn"));
    if (baseline) geometric.push_back(r.trials.at("geometric"));
  }
  report["cnn"] = model_report(cnn, map, dir, prefix, "CNN" + label_suffix);
  if (!baseline) return;
  report["geometric"] = model_report(geometric, map, dir, prefix + "geometric-", "geometric baseline" + label_suffix);
  report["both_solved"] = both_solved_report(experiment::paired_success(cnn, geometric), {"cnn", "the CNN"},
                                             {"geometric", "the baseline"}, label_suffix);
}

// Pair `i`'s (`r`'s) trial of `model` ("cnn" or "geometric"). \throws lmp::Error naming the file
// if it has none.
const experiment::PathTrial& trial_of(const experiment::PairStore& store, std::size_t i, const experiment::PairResult& r,
                                      const std::string& model) {
  const auto t = r.trials.find(model);
  if (t == r.trials.end()) throw Error(store.file(i).string() + ": has no trial of the " + model + " model (remove the file to run the pair again)");
  return t->second;
}

#ifdef LMP_HAVE_MUJOCO
// Pair `pair`'s spawn tilts. \throws lmp::Error naming the pair's file if an end is off the map.
experiment::SpawnTilts spawn_tilts_of(sim::RoverSimulator& simulator, const experiment::PairStore& store, std::size_t pair,
                                      const Eigen::Vector2d& start, const Eigen::Vector2d& goal) {
  try {
    return experiment::spawn_tilts(simulator, start, goal);
  } catch (const Error& e) {
    throw Error(store.file(pair).string() + ": " + e.what() + " (a pair of another map?)");
  }
}

// experiment.json's "on_spawnable_ground": the reports over the pairs `pairs` of `store` (their
// `results`) whose ends the rover settles on within `max_tilt` degrees of level, our stand-in
// for the paper's rule (experiment::on_spawnable_ground); each pair's tilts go into `pair_list`.
nlohmann::json spawnable_report(const experiment::PairStore& store, std::span<const std::size_t> pairs,
                                const std::vector<experiment::PairResult>& results, nlohmann::json& pair_list,
                                const nlohmann::json& parameters, const Heightmap& map, const std::filesystem::path& dir,
                                double max_tilt) {
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {  // an earlier report's, maybe of other pairs
    if (entry.path().filename().string().starts_with("spawnable-")) std::filesystem::remove(entry.path());
  }
  sim::RoverSimulator simulator(map, rover_parameters(parameters["setup"].get<std::string>()));
  std::vector<experiment::PairResult> kept;
  nlohmann::json ids = nlohmann::json::array();
  for (std::size_t k = 0; k < results.size(); ++k) {
    const experiment::SpawnTilts tilts = spawn_tilts_of(simulator, store, pairs[k], results[k].start, results[k].goal);
    pair_list[k]["start_tilt_degrees"] = tilts.start;
    pair_list[k]["goal_tilt_degrees"] = tilts.goal;
    if (experiment::on_spawnable_ground(tilts, max_tilt)) kept.push_back(results[k]), ids.push_back(pairs[k]);
  }
  nlohmann::json report{{"max_tilt_degrees", max_tilt}, {"pairs", ids}};
  const bool baseline = !parameters["baseline_parameters"].is_null();
  if (kept.empty()) {
    report["cnn"] = nullptr;
    if (baseline) report["geometric"] = report["both_solved"] = nullptr;
  } else {
    model_reports(report, kept, baseline, map, dir, "spawnable-", " on spawnable ground (" + std::to_string(kept.size()) + " pairs)");
  }
  return report;
}
#endif

// Writes experiment.json and the pictures into `dir`, over pairs `pairs` of `store` (all of
// them, or for a partial report those finished so far, recorded as "finished_pairs"). With
// MuJoCo, the report also holds the same figures over the pairs on spawnable ground (after the
// paper's rule; experiment::on_spawnable_ground with `max_tilt` degrees) under "on_spawnable_ground".
// `map` is the experiment's map if the caller has it read already, else it is read from the parameters.
void write_report(const experiment::PairStore& store, const nlohmann::json& parameters, std::span<const std::size_t> pairs,
                  const std::filesystem::path& dir, [[maybe_unused]] double max_tilt, const Heightmap* map = nullptr) {
  const std::optional<Heightmap> read = map ? std::nullopt : std::optional<Heightmap>(map_of(parameters));
  const Heightmap& terrain = map ? *map : *read;
  std::vector<experiment::PairResult> results;
  nlohmann::json pair_list = nlohmann::json::array();
  const bool baseline = !parameters["baseline_parameters"].is_null();
  for (const std::size_t i : pairs) {
    const auto& r = results.emplace_back(*store.load(i, sim::failure_names));
    trial_of(store, i, r, "cnn");
    if (baseline) trial_of(store, i, r, "geometric");
    pair_list.push_back({{"start", {r.start.x(), r.start.y()}}, {"goal", {r.goal.x(), r.goal.y()}}});
  }
  nlohmann::json report = parameters;
  if (pairs.size() < parameters["pairs"].get<std::size_t>()) report["finished_pairs"] = pairs;
  std::filesystem::create_directories(dir);
  model_reports(report, results, baseline, terrain, dir, "", "");
#ifdef LMP_HAVE_MUJOCO
  report["on_spawnable_ground"] = spawnable_report(store, pairs, results, pair_list, parameters, terrain, dir, max_tilt);
#else
  report["on_spawnable_ground"] = nullptr;
  std::cout << "no report on spawnable ground: it needs the rover simulator, and this lmp was built without MuJoCo\n";
#endif
  report["start_goal_pairs"] = pair_list;
  write_json(dir / "experiment.json", report);
  std::cout << "wrote " << dir.string() << "/experiment.json and the pictures\n";
}

// Writes the report into `dir` if every pair is in `store`; else says how many are missing.
// Returns whether it wrote the report.
bool write_report_if_complete(const experiment::PairStore& store, const nlohmann::json& parameters,
                              const std::filesystem::path& dir, double max_tilt, const Heightmap* map = nullptr) {
  const std::size_t n = parameters["pairs"].get<std::size_t>();
  if (const auto missing = store.missing(n); !missing.empty()) {
    std::cout << n - missing.size() << " of " << n << " pairs finished in " << store.directory().string()
              << "; the report follows when every shard has run (the last one writes it, or lmp experiment merge)\n";
    return false;
  }
  write_report(store, parameters, store.finished(n), dir, max_tilt, map);
  std::filesystem::remove_all(dir / "partial");  // superseded
  return true;
}

// --spawn-tilt: which pairs the report's "on_spawnable_ground" keeps (a report's choice, not
// the experiment's: pairs are planned and run whatever it is).
void spawn_tilt_option(Command& c) {
  c.option("spawn-tilt", "DEG",
           "report also on the pairs where the rover, put down at either end, settles within DEG\n"
           "of level (spawnable ground: the paper kept only such pairs; a report's choice, not the\n"
           "experiment's; needs MuJoCo)",
           std::to_string(experiment::rover_spawn_max_tilt_degrees));
}
double spawn_tilt_of(const Command& c) {
  const double degrees = c.positive("spawn-tilt");
  if (degrees > 90) c.fail("--spawn-tilt must be in (0, 90] degrees, got " + c.text("spawn-tilt"));
  return degrees;
}

}  // namespace

Command experiment_command() {
  Command c("experiment paths",
            "The paper's path experiment (Sec. V-A): random start/goal pairs inside a mask, each\n"
            "planned with RRT* (survival risk, plus a cost per second with --duration-weight; tau 0.5,\n"
            "range 0.45 m; rover: heading fixed towards the goal, rover-se2: each motion estimated\n"
            "from the heading the rover arrives with) and executed in MuJoCo; reports Table I\n"
            "(counts and AUC of single motions, paths and sub-paths), the executed success rate,\n"
            "the sub-path calibration and the predicted vs measured durations (3 s bins), as JSON\n"
            "and PNG.\n"
            "Each finished pair is kept in OUT/pairs: an interrupted run resumes where it stopped\n"
            "(run it again with the same options), and shards (--shard i/n, e.g. one per machine\n"
            "under GNU parallel or a Slurm array) run their pairs into the same directory or into\n"
            "their own, merged by lmp experiment merge. Run again with more --pairs to add pairs to an\n"
            "experiment: the first ones are the same whatever the count.");
  c.required("setup", "rover|rover-se2", "the rover with its start heading fixed, or arriving with its heading of travel")
      .required("map", "FILE.{png,npy}", "heightmap")
      .required("resolution", "M", "metres per cell of the heightmap")
      .option("height-scale", "M", "PNG only: metres at the largest grey value", "1")
      .option("mask", "FILE.png", "starts and goals where non-zero, the map's size (default: all but 0.7 m)")
      .option("weights", "W.safetensors", "the rover's network", "models/rover.safetensors")
      .option("baseline", "MODEL.json", "also plan and run every pair with this geometric baseline (lmp baseline)")
      .option("pairs", "N", "start/goal pairs", "100")
      .option("min-distance", "M", "least distance between start and goal", "3")
      .option("threads", "T", "pairs planned and executed at once", "1")
      .option("seed", "N", "random seed of the pairs and planners", "0")
      .option("shard", "i/n", "run only the pairs k with k mod n = i", "0/1")
      .option("steering", "towards-target|along-line",
              "the simulated rover's controller (default: the setup's, rover towards the target,\n"
              "rover-se2 along the line; e.g. the fixed-heading plans driven as rover-se2 drives)")
      .required("out", "DIR", "directory for experiment.json, the pictures and the finished pairs (DIR/pairs)");
  duration_weight_option(c);
  min_radius_option(c);
  spawn_tilt_option(c);
  budget_options(c, "per pair");
  return c;
}

int run_experiment(const Command& c) {
  if (c.text("setup") != "rover" && c.text("setup") != "rover-se2") {
    c.fail("--setup must be rover or rover-se2 (the differential drive has lmp experiment door)");
  }
  if (c.is_set("steering") && c.text("steering") != "towards-target" && c.text("steering") != "along-line") {
    c.fail("--steering must be towards-target or along-line, got '" + c.text("steering") + "'");
  }
  const Budget budget = planning_budget(c);
  const nlohmann::json parameters = parameters_of(c, budget);
  [[maybe_unused]] const double max_tilt = spawn_tilt_of(c);
#ifndef LMP_HAVE_MUJOCO
  no_mujoco(c);
#else
  using Setup = RoverSetup;
  const auto [shard, shards] = shard_of(c);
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
  const std::size_t n = parameters["pairs"].get<std::size_t>();
  const int threads = int(c.count("threads", 256));
  const std::uint64_t seed = c.seed("seed");
  Rng rng(seed);
  const auto pairs = experiment::random_pairs(*map, allowed, n, c.positive("min-distance"), rng);

  const std::filesystem::path dir = c.text("out");
  const experiment::PairStore store(dir / "pairs", parameters);
  std::vector<std::size_t> todo;
  for (std::size_t i = shard; i < n; i += shards) {
    if (!store.has(i)) todo.push_back(i);
  }
  if (todo.size() < (n - shard + shards - 1) / shards) {
    std::cout << "resuming: " << (n - shard + shards - 1) / shards - todo.size() << " pairs of this shard already in "
              << store.directory().string() << "\n";
  }
  ProgressBar bar("pairs", todo.size());
  const bool se2 = c.text("setup") == RoverSe2Setup::name;
  const RiskAndDuration cost{duration_weight_of(c)};  // the same for both models, as is the radius
  const double min_radius = min_radius_of(c, RoverSetup::range);
  sim::RoverParameters rover = rover_parameters(c.text("setup"));
  if (c.is_set("steering")) {
    rover.steering = c.text("steering") == "along-line" ? sim::RoverSteering::along_line : sim::RoverSteering::towards_target;
  }
  parallel_for(todo.size(), threads, [&] { return std::make_unique<sim::RoverSimulator>(*map, rover); },
               [&](std::size_t k, std::unique_ptr<sim::RoverSimulator>& simulator) {
                 const std::size_t i = todo[k];
                 const Eigen::Vector2d &start = pairs[i].first, &goal = pairs[i].second;
                 const double heading = experiment::start_heading(start, goal);
                 const Rng noise(derive_seed(seed, i));  // the same start for both models
                 experiment::PairResult result{start, goal, {}};
                 const auto cnn = [&]<class S>(S) {
                   return plan_and_run<typename S::Space>(rover_model<S>(net, map, heading), *map, *simulator, start, goal,
                                                          heading, budget, cost, min_radius, seed + i, noise);
                 };
                 result.trials["cnn"] = se2 ? cnn(RoverSe2Setup{}) : cnn(RoverSetup{});
                 if (baseline) {
                   result.trials["geometric"] = plan_and_run<Setup::Space>(GeometricModel(traversability, *baseline, heading),
                                                                           *map, *simulator, start, goal, heading, budget, cost,
                                                                           min_radius, seed + i, noise);
                 }
                 store.save(i, result, sim::failure_names);
               },
               [&](std::size_t) { bar.add(1); });
  bar.finish();
  write_report_if_complete(store, parameters, dir, max_tilt, map.get());
  return 0;
#endif
}

Command merge_command() {
  Command c("experiment merge",
            "Merges the finished pairs of lmp experiment paths shards run into separate directories\n"
            "(e.g. on machines without a shared disk) into OUT/pairs, checking that they are of the\n"
            "same experiment, and writes the report once every pair is there. With --partial it\n"
            "reports on the pairs finished so far, into OUT/partial, while the experiment runs.");
  c.required("out", "DIR", "the experiment's directory (lmp experiment paths --out), receives the report")
      .option("from", "DIR,DIR,...", "other shards' output directories whose pairs to copy into DIR/pairs")
      .flag("partial", "while pairs are missing, report on the finished ones (OUT/partial; all there: the report)");
  spawn_tilt_option(c);
  return c;
}

int run_merge(const Command& c) {
  const double max_tilt = spawn_tilt_of(c);
  const std::filesystem::path dir = c.text("out");
  std::vector<std::filesystem::path> sources;
  if (c.is_set("from")) {
    const std::string list = c.text("from");
    for (std::size_t begin = 0; begin <= list.size();) {
      const std::size_t end = std::min(list.find(',', begin), list.size());
      if (end == begin) c.fail("--from needs directories separated by commas, got '" + list + "'");
      sources.emplace_back(list.substr(begin, end - begin));
      begin = end + 1;
    }
  }
  // The experiment's parameters: DIR's own, else the first shard's.
  const std::filesystem::path defining =
      std::filesystem::exists(dir / "pairs" / "parameters.json") || sources.empty() ? dir / "pairs" : sources.front() / "pairs";
  const nlohmann::json parameters =
      checked_parameters(experiment::PairStore::read_parameters(defining), (defining / "parameters.json").string());
  const experiment::PairStore store(dir / "pairs", parameters);
  const std::size_t n = parameters["pairs"].get<std::size_t>();
  std::size_t copied = 0;
  for (const auto& source : sources) {
    if (experiment::PairStore::read_parameters(source / "pairs") != parameters) {
      c.fail(source.string() + " holds the pairs of another experiment than " + defining.string());
    }
    const auto shard = experiment::PairStore::reader(source / "pairs");
    for (std::size_t i = 0; i < n; ++i) {
      if (store.has(i)) continue;
      if (const auto r = shard.load(i, sim::failure_names)) store.save(i, *r, sim::failure_names), ++copied;
    }
  }
  if (!sources.empty()) std::cout << "copied " << copied << " pairs into " << store.directory().string() << "\n";
  if (const auto finished = store.finished(n); c.is_set("partial") && finished.size() < n) {
    if (finished.empty()) c.fail("no pair of " + store.directory().string() + " has finished yet: nothing to report");
    std::cout << "partial report: " << finished.size() << " of " << n << " pairs finished\n";
    write_report(store, parameters, finished, dir / "partial", max_tilt);
    return 0;
  }  // with every pair finished, --partial writes the whole report
  if (!write_report_if_complete(store, parameters, dir, max_tilt)) {
    const auto missing = store.missing(n);
    c.fail(std::to_string(missing.size()) + " of " + std::to_string(n) + " pairs are missing (the first: pair " +
           std::to_string(missing.front()) + "): run the shards that hold them, or give their directories with --from");
  }
  return 0;
}

namespace {

// One model's trials in an experiment: --first / --second "DIR" or "DIR:MODEL".
struct ModelTrials {
  std::filesystem::path dir;
  std::string model = "cnn";
  nlohmann::json parameters;
  std::string label() const { return dir.string() + ":" + model; }
};

ModelTrials model_trials_of(const Command& c, const std::string& option) {
  const std::string text = c.text(option);
  ModelTrials m;
  m.dir = text;
  // DIR:MODEL, unless DIR itself holds the colon (an existing directory, say runs/12:30).
  if (const auto colon = text.rfind(':'); colon != std::string::npos && !std::filesystem::is_directory(text)) {
    m.dir = text.substr(0, colon), m.model = text.substr(colon + 1);
    if (m.model != "cnn" && m.model != "geometric") {
      c.fail("--" + option + " " + text + ": the model after ':' must be cnn or geometric, got '" + m.model +
             "' (or no directory is called " + text + ")");
    }
  }
  const std::filesystem::path pairs = m.dir / "pairs";
  m.parameters = checked_parameters(experiment::PairStore::read_parameters(pairs), (pairs / "parameters.json").string());
  if (m.model == "geometric" && m.parameters["baseline_parameters"].is_null()) {
    c.fail(m.dir.string() + " ran no geometric baseline (lmp experiment paths --baseline): compare its cnn");
  }
  return m;
}

// Refuses two experiments whose pairs are drawn differently; the pairs' own ends are checked too.
void check_same_pairs(const Command& c, const ModelTrials& first, const ModelTrials& second) {
  if (first.model == second.model && std::filesystem::equivalent(first.dir, second.dir)) {
    c.fail("--first and --second are both " + first.label() + ": compare two experiments, or DIR:cnn with DIR:geometric");
  }
  for (const char* key : {"map", "resolution", "height_scale", "mask", "min_distance", "seed"}) {
    const auto value = [&](const ModelTrials& m) { return m.parameters.contains(key) ? m.parameters[key].dump() : "none"; };
    if (value(first) != value(second)) {
      c.fail(first.dir.string() + " and " + second.dir.string() + " are not on the same pairs (\"" + key + "\": " + value(first) +
             " in --first, " + value(second) + " in --second)");
    }
  }
}

// The pairs finished in both experiments, in order, and each side's trial of them.
struct ComparedPairs {
  std::vector<std::size_t> ids;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> ends;
  std::vector<experiment::PathTrial> first, second;
};

ComparedPairs compared_pairs(const ModelTrials& first, const ModelTrials& second) {
  // Read only: either may be running.
  const auto a = experiment::PairStore::reader(first.dir / "pairs"), b = experiment::PairStore::reader(second.dir / "pairs");
  ComparedPairs out;
  const std::size_t n = std::min(first.parameters["pairs"].get<std::size_t>(), second.parameters["pairs"].get<std::size_t>());
  for (std::size_t i = 0; i < n; ++i) {
    const auto ra = a.load(i, sim::failure_names), rb = b.load(i, sim::failure_names);
    if (!ra || !rb) continue;
    if (ra->start != rb->start || ra->goal != rb->goal) {
      throw Error(a.file(i).string() + " and " + b.file(i).string() + " hold other starts or goals: not the same pairs");
    }
    out.ids.push_back(i), out.ends.emplace_back(ra->start, ra->goal);
    out.first.push_back(trial_of(a, i, *ra, first.model)), out.second.push_back(trial_of(b, i, *rb, second.model));
  }
  if (out.ids.empty()) {
    throw Error("no pair has finished in both " + first.dir.string() + " and " + second.dir.string() + ": nothing to compare yet");
  }
  return out;
}

// What one side did over the compared pairs, as JSON and as one printed line.
nlohmann::json side_report(const ModelTrials& m, std::span<const experiment::PathTrial> trials, const std::string& label_suffix) {
  std::size_t solved = 0, succeeded = 0;
  double predicted = 0;
  for (const auto& t : trials) {
    if (!t.solved) continue;
    ++solved, succeeded += t.run.success(), predicted += experiment::predicted_path_success(t);
  }
  const auto per_solved = [&](double x) { return solved ? nlohmann::json(x / double(solved)) : nlohmann::json(nullptr); };
  std::cout << m.label() << label_suffix << ": " << solved << " of " << trials.size() << " pairs solved";
  if (solved) {
    std::cout << ", executed success " << 100.0 * double(succeeded) / double(solved) << "% (predicted "
              << 100.0 * predicted / double(solved) << "%)";
  }
  std::cout << "\n";
  nlohmann::json j{{"experiment", m.dir.string()}, {"model", m.model}, {"setup", m.parameters["setup"]}, {"solved", solved},
                   {"executed_success_rate", per_solved(double(succeeded))}, {"mean_predicted_path_success", per_solved(predicted)}};
  // What this side planned with, so that the file says what was compared.
  for (const char* key :
       {"weights", "planning_seconds", "planning_iterations", "planning_nodes", "planning_clock", "steering", "duration_weight",
        "min_radius"}) {
    if (m.parameters.contains(key)) j[key] = m.parameters[key];
  }
  if (m.model == "geometric") j["baseline_parameters"] = m.parameters["baseline_parameters"];
  return j;
}

// Both sides and how they compare, over the trials `first` and `second` of the same pairs.
nlohmann::json comparison(const ModelTrials& a, const ModelTrials& b, std::span<const experiment::PathTrial> first,
                          std::span<const experiment::PathTrial> second, const std::string& label_suffix) {
  nlohmann::json j{{"first", side_report(a, first, label_suffix)}, {"second", side_report(b, second, label_suffix)}};
  j["both_solved"] = both_solved_report(experiment::paired_success(first, second), {"first", a.label()}, {"second", b.label()},
                                        label_suffix);
  return j;
}

}  // namespace

Command compare_command() {
  Command c("experiment compare",
            "Compares two models on the same start/goal pairs, pair by pair.\n"
            "The two experiments of lmp experiment paths must share their map, mask, minimum distance\n"
            "and seed (e.g. rover-se2 against its fixed-heading ablation, or two --duration-weight\n"
            "values), or be one experiment's two models. Over the pairs finished in both: each side's\n"
            "solved pairs, executed success and mean predicted path success; on the pairs both solve,\n"
            "each side's executed successes, the pairs where only one succeeded and an exact sign\n"
            "test; the same on spawnable ground.");
  c.required("first", "DIR[:MODEL]", "an experiment's directory and its model (cnn or geometric; default cnn)")
      .required("second", "DIR[:MODEL]", "the other")
      .option("out", "FILE.json", "also write the comparison as JSON");
  spawn_tilt_option(c);
  return c;
}

int run_compare(const Command& c) {
  [[maybe_unused]] const double max_tilt = spawn_tilt_of(c);
  const ModelTrials first = model_trials_of(c, "first"), second = model_trials_of(c, "second");
  check_same_pairs(c, first, second);
  const ComparedPairs pairs = compared_pairs(first, second);
  std::cout << "compared " << pairs.ids.size() << " pairs finished in both\n";
  nlohmann::json report = comparison(first, second, pairs.first, pairs.second, "");
  report["pairs"] = pairs.ids.size();
  report["compared_pairs"] = pairs.ids;
#ifdef LMP_HAVE_MUJOCO
  const Heightmap map = [&] {
    try {
      return map_of(first.parameters);
    } catch (const Error& e) {
      throw Error(std::string(e.what()) + " (the map of " + (first.dir / "pairs" / "parameters.json").string() + ")");
    }
  }();
  sim::RoverSimulator simulator(map, rover_parameters(first.parameters["setup"].get<std::string>()));
  const auto store = experiment::PairStore::reader(first.dir / "pairs");
  std::vector<experiment::PathTrial> kept_first, kept_second;
  nlohmann::json kept = nlohmann::json::array();  // as in experiment.json: the pairs' numbers
  ProgressBar bar("spawn tilts", pairs.ids.size());
  for (std::size_t k = 0; k < pairs.ids.size(); ++k, bar.add(1)) {
    const auto& [start, goal] = pairs.ends[k];
    if (!experiment::on_spawnable_ground(spawn_tilts_of(simulator, store, pairs.ids[k], start, goal), max_tilt)) continue;
    kept_first.push_back(pairs.first[k]), kept_second.push_back(pairs.second[k]), kept.push_back(pairs.ids[k]);
  }
  bar.finish();
  nlohmann::json spawnable = comparison(first, second, kept_first, kept_second,
                                        " on spawnable ground (" + std::to_string(kept.size()) + " pairs)");
  spawnable["max_tilt_degrees"] = max_tilt;
  spawnable["pairs"] = kept;
  report["on_spawnable_ground"] = spawnable;
#else
  report["on_spawnable_ground"] = nullptr;
  std::cout << "no comparison on spawnable ground: it needs the rover simulator, and this lmp was built without MuJoCo\n";
#endif
  if (c.is_set("out")) {
    write_json(c.text("out"), report);
    std::cout << "wrote " << c.text("out") << "\n";
  }
  return 0;
}

}  // namespace lmp::cli
