// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// lmp plan: a path over a heightmap with a learned local-motion model; lmp weights: a freshly
// initialised network.

#include <charconv>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/planner/plan_json.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/nn/initialise.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/planner/rrt.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/planner/sst.hpp>
#include <lmp/terrain/heightmap_io.hpp>
#include <lmp/viz/plan_picture.hpp>

#include "commands.hpp"
#include "runs.hpp"

namespace lmp::cli {
namespace {

struct Query {
  Pose2<double> start;
  Pose2<double> goal;
  bool goal_heading = false;
  double tolerance;
  double tau;
  Budget budget;
  std::uint64_t seed;
};

// Everything a plan file and its picture hold, whatever the setup.
template <class PlanT, class Planner, class PoseOf>
int finish(const Command& c, const Heightmap& map, const Query& q, const PlanT& plan, const Planner& planner,
           PoseOf pose) {
  using State = typename decltype(plan.states)::value_type;
  const PlanFields<State> states{{"x", "y", "theta"}, [&](const State& s) {
                                   const Pose2<double> p = pose(s);
                                   return std::vector<double>{p.x, p.y, p.theta};
                                 }};
  nlohmann::json j;
  if constexpr (requires { plan.controls; }) {
    j = plan_json(c.text("setup"), plan, states, twist_fields());
  } else {
    j = plan_json(c.text("setup"), plan, states);
  }
  j["planner"] = c.is_set("planner") ? c.text("planner") : (c.text("setup") == "diffdrive" ? "sst" : "rrtstar");
  j["map"] = c.text("map");
  j["tau"] = q.tau;
  if (j["planner"] == "rrtstar") j["min_radius"] = min_radius_of(c, c.positive("range"));
  if (const double w = duration_weight_of(c); w > 0) j["duration_weight"] = w;  // else the survival risk alone
  j["seed"] = q.seed;
  j["start"] = {q.start.x, q.start.y, q.start.theta};
  j["goal"] = {{"position", {q.goal.x, q.goal.y}}, {"tolerance", q.tolerance}};
  if (q.goal_heading) j["goal"]["heading"] = q.goal.theta;
  j.update(budget_json(q.budget));
  write_json(c.text("out"), j);
  const auto& s = plan.stats;
  std::cout << s.iterations << " iterations in " << s.seconds << " s: " << s.tree_size << " nodes, " << s.features_calls
            << " features and " << s.estimate_calls << " head calls, " << s.rejected_infeasible << " infeasible and "
            << s.rejected_out_of_range << " out-of-range motions\n";
  if (plan.solved) {
    std::cout << "path of " << plan.estimates.size() << " motions: success probability " << plan.success_probability()
              << ", expected duration " << plan.expected_duration() << ", cost " << plan.cost << "\n";
  } else {
    std::cout << "no path found within the budget\n";
  }
  std::cout << "wrote " << c.text("out") << "\n";
  if (c.is_set("picture")) {
    std::vector<TreeEdge<Eigen::Vector2d>> edges;
    for (const auto& e : planner.tree_edges()) edges.push_back({pose(e.from).position(), pose(e.to).position(), e.success});
    std::vector<Eigen::Vector2d> path;
    std::vector<double> success;
    for (const auto& s2 : plan.states) path.push_back(pose(s2).position());
    for (const auto& e : plan.estimates) success.push_back(e.success);
    if (path.empty()) path.push_back(q.start.position());
    write_png(c.text("picture"), plan_picture(map, edges, path, success, q.goal.position(), q.tolerance));
    std::cout << "wrote " << c.text("picture") << "\n";
  }
  return plan.solved ? 0 : 3;
}

template <class Net>
std::shared_ptr<const Net> load_network(const Command& c) {
  auto net = std::make_shared<Net>();
  nn::load_weights(*net, c.text("weights"));
  return net;
}

// RoverSetup plans over positions with the start's heading; RoverSe2Setup over poses with the
// heading of arrival.
template <class Setup>
int plan_rover(const Command& c, std::shared_ptr<const Heightmap> map, const Query& q) {
  const double range = c.positive("range");
  const double min_radius = min_radius_of(c, range);
  const auto net = load_network<typename Setup::Net>(c);
  const typename Setup::Model model = rover_model<Setup>(net, map, q.start.theta);
  const Box<double, 2> inside = rover_planning_box(*map);
  for (const auto& [p, what] : {std::pair{q.start.position(), "start"}, std::pair{q.goal.position(), "goal"}}) {
    if (!inside.contains(p)) {
      c.fail(std::string("the rover's ") + what + " lies within " + std::to_string(Setup::map_margin) +
             " m of the map's edge, where its model has no data: move it inside");
    }
  }
  using State = typename Setup::Space::State;
  const typename Setup::Space space(inside);
  const State start = rover_state<State>(q.start);
  const Goal<State> goal{rover_state<State>({q.goal.x, q.goal.y, 0}), q.tolerance};
  const auto pose = [&](const State& s) { return rover_pose(s, q.start.theta); };
  const std::string planner = c.is_set("planner") ? c.text("planner") : "rrtstar";
  const RiskAndDuration cost{duration_weight_of(c)};
  if (planner == "rrt") {
    if (c.is_set("min-radius")) c.fail("--min-radius is RRT*'s rewiring radius: RRT does not rewire");
    Rrt<typename Setup::Space, typename Setup::Model, RiskAndDuration> rrt(
        space, model, cost, {.range = range, .tau = q.tau, .seed = q.seed, .budget = q.budget});
    return finish(c, *map, q, rrt.solve(start, goal), rrt, pose);
  }
  if (planner == "rrtstar") {
    RrtStar<typename Setup::Space, typename Setup::Model, RiskAndDuration> rrt_star(
        space, model, cost, {.range = range, .tau = q.tau, .min_radius = min_radius, .seed = q.seed, .budget = q.budget});
    return finish(c, *map, q, rrt_star.solve(start, goal), rrt_star, pose);
  }
  c.fail("--planner " + planner + " does not plan for the rover: use rrt or rrtstar (sst needs --setup diffdrive)");
}

int plan_diffdrive(const Command& c, std::shared_ptr<const Heightmap> map, const Query& q) {
  using Setup = DiffDriveSetup;
  if (c.is_set("planner") && c.text("planner") != "sst") {
    c.fail("--planner " + c.text("planner") + " does not plan for the differential drive: use sst");
  }
  if (c.is_set("duration-weight")) c.fail("--duration-weight is for the rover's planners: the differential drive's SST counts edges");
  if (c.is_set("min-radius")) c.fail("--min-radius is the rover's RRT* rewiring radius: the differential drive plans with SST");
  const Setup::Model model(load_network<Setup::Net>(c), map, Setup::geometry);
  const Setup::System system(Setup::Space(Box<double, 2>(map->origin(), map->origin() + map->extent()), Setup::heading_weight));
  Goal<Pose2<double>> goal{q.goal, q.tolerance};
  if (q.goal_heading) goal.heading_tolerance = c.positive("heading-tolerance");
  Sst<Setup::System, Setup::Model, EdgeCount> sst(system, model, {}, {.tau = q.tau, .seed = q.seed, .budget = q.budget});
  return finish(c, *map, q, sst.solve(q.start, goal), sst, [](const Pose2<double>& p) { return p; });
}

}  // namespace

Command plan_command() {
  Command c("plan", "Plans a path over a heightmap with a learned local-motion model and writes the\n"
                    "plan as JSON (and a picture of the terrain, the tree and the path coloured by\n"
                    "each motion's success probability). Exit status 3: no path within the budget.\n"
                    "  rover:     RRT or RRT* over positions with the start's heading, survival risk\n"
                    "             (with --duration-weight, RRT* adds a cost per predicted second)\n"
                    "  rover-se2: RRT or RRT* over poses with the heading the rover arrives with\n"
                    "  diffdrive: SST over poses with unicycle controls held 1 s, one unit per edge");
  c.required("setup", "rover|rover-se2|diffdrive", "robot and model setup")
      .required("map", "FILE.{png,npy}", "heightmap")
      .required("resolution", "M", "metres per cell of the heightmap")
      .option("height-scale", "M", "PNG only: metres at the largest grey value", "1")
      .required("weights", "W.safetensors", "network weights for the setup (lmp weights writes untrained ones)")
      .required("start", "x,y,theta", "start pose (metres, radians)")
      .required("goal", "x,y[,theta]", "goal position, and heading for diffdrive")
      .option("goal-tolerance", "M", "goal radius in metres (default: 0.3 rover, 0.1 diffdrive)")
      .option("heading-tolerance", "RAD", "diffdrive, with a goal heading: radians", "0.3")
      .option("planner", "rrt|rrtstar|sst", "planner (default: rrtstar rover, sst diffdrive)")
      .option("tau", "T", "feasibility threshold in (0, 1) (default: 0.5 rover, 0.98 diffdrive)")
      .option("range", "M", "rover: longest motion in metres", "0.45")
      .option("seed", "N", "random seed; the same seed gives the same plan", "0")
      .required("out", "PLAN.json", "plan to write")
      .option("picture", "PLAN.png", "picture to write");
  budget_options(c, "of the plan");
  duration_weight_option(c);
  min_radius_option(c);
  return c;
}

int run_plan(const Command& c) {
  const std::string setup = c.text("setup");
  if (setup != "rover" && setup != "rover-se2" && setup != "diffdrive") {
    c.fail("--setup must be rover, rover-se2 or diffdrive, got '" + setup + "'");
  }
  const bool rover = setup != "diffdrive";
  auto map = std::make_shared<const Heightmap>(
      read_heightmap(c.text("map"), {.resolution = c.positive("resolution"), .height_scale = c.positive("height-scale")}));
  Query q;
  const auto start = numbers(c, "start", 3, 3);
  const auto goal = numbers(c, "goal", 2, 3);
  q.start = {start[0], start[1], wrap_angle(start[2])};
  q.goal = {goal[0], goal[1], goal.size() == 3 ? wrap_angle(goal[2]) : 0.0};
  q.goal_heading = goal.size() == 3;
  if (rover && q.goal_heading) c.fail("--goal takes x,y for the rover: it arrives with the heading it drives in");
  for (const auto& [p, what] : {std::pair{q.start.position(), "start"}, std::pair{q.goal.position(), "goal"}}) {
    if (!map->contains(p.x(), p.y())) {
      c.fail(std::string("the ") + what + " (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
             ") lies outside the map, which spans (" + std::to_string(map->origin().x()) + ", " +
             std::to_string(map->origin().y()) + ") to (" + std::to_string((map->origin() + map->extent()).x()) + ", " +
             std::to_string((map->origin() + map->extent()).y()) + ")");
    }
  }
  q.tolerance = c.is_set("goal-tolerance") ? c.positive("goal-tolerance")
                                           : (rover ? RoverSetup::goal_tolerance : DiffDriveSetup::goal_tolerance);
  q.tau = c.is_set("tau") ? c.real("tau") : (rover ? RoverSetup::tau : DiffDriveSetup::tau);
  if (!(q.tau > 0 && q.tau < 1)) c.fail("--tau must lie in (0, 1), got " + c.text("tau"));
  q.budget = planning_budget(c);
  q.seed = c.seed("seed");
  if (setup == "rover") return plan_rover<RoverSetup>(c, map, q);
  if (setup == "rover-se2") return plan_rover<RoverSe2Setup>(c, map, q);
  return plan_diffdrive(c, map, q);
}

Command weights_command() {
  Command c("weights", "Writes a freshly initialised network for a setup (He-uniform weights, zero\n"
                       "biases): the starting point of training. Its estimates mean nothing yet.");
  c.required("setup", "rover|rover-se2|diffdrive", "which network (rover-se2: the rover's)")
      .option("seed", "N", "random seed of the initialisation", "0")
      .required("out", "W.safetensors", "weights to write");
  return c;
}

int run_weights(const Command& c) {
  const std::string setup = c.text("setup");
  const auto write = [&]<class Net>(Net& net) {
    nn::initialise(net, c.seed("seed"));
    nn::save_weights(net, c.text("out"));
    std::cout << "wrote " << c.text("out") << ": untrained " << Net::Arch::name << " (" << Net::parameter_count
              << " parameters)\n";
  };
  if (setup == RoverSetup::name || setup == RoverSe2Setup::name) {
    auto net = std::make_unique<RoverSetup::Net>();
    write(*net);
  } else if (setup == "diffdrive") {
    auto net = std::make_unique<DiffDriveSetup::Net>();
    write(*net);
  } else {
    c.fail("--setup must be rover, rover-se2 or diffdrive, got '" + setup + "'");
  }
  return 0;
}

}  // namespace lmp::cli
