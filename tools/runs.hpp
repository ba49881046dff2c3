// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// What lmp plan, lmp execute and the experiments share: maps, numbers, budgets and start
// noise from the options.

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/experiment/start_noise.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/parallel.hpp>
#include <lmp/planner/budget.hpp>
#include <lmp/space/bounds.hpp>
#include <lmp/sim/tracking.hpp>
#include <lmp/terrain/heightmap_io.hpp>
#ifdef LMP_HAVE_MUJOCO
#include <lmp/sim/execution.hpp>
#include <lmp/sim/rover.hpp>
#endif

#include "cli.hpp"
#include "progress.hpp"

namespace lmp::cli {

#ifdef LMP_HAVE_MUJOCO
/// The simulated rover of a setup: the SE(2) rover tracks the line to each waypoint, so that it
/// arrives with the heading its plan expects.
inline sim::RoverParameters rover_parameters(std::string_view setup) {
  sim::RoverParameters p;
  if (setup == RoverSe2Setup::name) p.steering = sim::RoverSteering::along_line;
  return p;
}

/// The rover driving to each of `states` in turn from the first moved by `noise`.
inline sim::PlanRun run_rover(sim::RoverSimulator& simulator, std::vector<Pose2<double>> states,
                              const experiment::StartNoise& noise, Rng& rng) {
  states.front() = experiment::jittered(states.front(), noise, rng);
  return sim::execute_waypoints(simulator, states);
}
#else
[[noreturn]] inline void no_mujoco(const Command& c) {
  c.fail("this lmp was built without MuJoCo, which the rover needs: run scripts/setup, then build again");
}
#endif

/// How a diffdrive plan runs: tracked with feedback on its true pose (a localised robot), or its
/// controls replayed open loop (where any start error stays).
enum class Execution { closed_loop, open_loop };

/// --execution: closed-loop (default) or open-loop.
inline Execution execution_of(const Command& c) {
  const std::string e = c.text("execution");
  if (e != "closed-loop" && e != "open-loop") c.fail("--execution must be closed-loop or open-loop, got '" + e + "'");
  return e == "closed-loop" ? Execution::closed_loop : Execution::open_loop;
}

/// A diffdrive plan (its start and controls) run from its start moved by `noise`.
inline sim::PlanRun run_diffdrive(const sim::DiffDriveSimulator& simulator, const Pose2<double>& planned_start,
                                  const std::vector<Twist>& controls, Execution execution,
                                  const experiment::StartNoise& noise, Rng& rng) {
  const Pose2<double> start = experiment::jittered(planned_start, noise, rng);
  const double duration = UnicycleLimits{}.duration;
  return execution == Execution::closed_loop ? sim::execute_tracking(simulator, start, planned_start, controls, duration)
                                             : sim::execute_controls(simulator, start, controls, duration);
}

/// The noise from --position-noise and --heading-noise, by default the setup's
/// (experiment::rover_start_noise, diffdrive_start_noise).
inline experiment::StartNoise start_noise(const Command& c, bool rover) {
  experiment::StartNoise n = rover ? experiment::rover_start_noise : experiment::diffdrive_start_noise;
  if (c.is_set("position-noise")) n.position = c.real("position-noise");
  if (c.is_set("heading-noise")) n.heading = c.real("heading-noise");
  if (!(n.position >= 0 && n.heading >= 0 && std::isfinite(n.position + n.heading))) {
    c.fail("--position-noise and --heading-noise must be finite and not negative");
  }
  return n;
}

/// The planning budget from --time, --clock, --iterations and --nodes: --time counts wall-clock
/// seconds, or with --clock cpu the planning thread's CPU seconds, which a loaded or shared
/// machine does not shorten (shards of an experiment on busy hosts get the same search). With
/// several, whichever ends first; counts without --time are the only limits, so runs reproduce.
/// --nodes needs another limit: a tree may stop growing (SST's pruned tree, RRT* whose radius
/// falls below the shortest motion, a start with no feasible motion).
inline Budget planning_budget(const Command& c) {
  Budget b;
  if (c.is_set("iterations")) b.max_iterations = std::size_t(c.count("iterations", std::int64_t(1) << 40));
  if (c.is_set("nodes")) {
    if (!c.is_set("iterations") && !c.is_set("time")) {
      c.fail("--nodes needs --iterations or --time as well: a tree may stop growing before it has that many nodes");
    }
    b.max_tree_size = std::size_t(c.count("nodes", std::int64_t(1) << 40));
  }
  const bool counted = c.is_set("iterations") || c.is_set("nodes");
  const std::string clock = c.text("clock");
  if (clock != "wall" && clock != "cpu") c.fail("--clock must be wall or cpu, got '" + clock + "'");
  if (clock == "cpu" && counted && !c.is_set("time")) c.fail("--clock cpu needs --time (it says what --time counts)");
  if (!counted || c.is_set("time")) (clock == "cpu" ? b.max_cpu_seconds : b.max_wall_seconds) = c.positive("time");
  return b;
}

/// Declares --time, --clock, --iterations and --nodes, the options planning_budget reads.
inline Command& budget_options(Command& c, const std::string& per) {
  return c.option("time", "S", "planning time " + per + ", seconds (none if --iterations is given without it)", "10")
      .option("clock", "wall|cpu", "what --time counts: wall-clock or the planning thread's CPU seconds", "wall")
      .option("iterations", "N", "planning iterations " + per + " (default: none; without --time: reproducible plans)")
      .option("nodes", "N", "tree nodes " + per + " at which planning stops (live ones in SST; default: none; the paper's "
                            "RRT* trees had about 10000); needs --iterations (reproducible) or --time too");
}

/// A budget in a report: planning_seconds and planning_iterations (null where there is no such
/// limit), and only where they are set (so that earlier reports and experiments stay as they
/// were) "planning_nodes" and, for a CPU-time budget, "planning_clock": "cpu".
inline nlohmann::json budget_json(const Budget& b) {
  const auto limit = [](auto value, auto none) { return value == none ? nlohmann::json(nullptr) : nlohmann::json(value); };
  const bool cpu = std::isfinite(b.max_cpu_seconds);
  nlohmann::json j{{"planning_seconds", limit(cpu ? b.max_cpu_seconds : b.max_wall_seconds, std::numeric_limits<double>::infinity())},
                   {"planning_iterations", limit(b.max_iterations, std::numeric_limits<std::size_t>::max())}};
  if (b.max_tree_size != std::numeric_limits<std::size_t>::max()) j["planning_nodes"] = b.max_tree_size;
  if (cpu) j["planning_clock"] = "cpu";
  return j;
}

inline void duration_weight_option(Command& c) {
  c.option("duration-weight", "W", "rover, rover-se2: RRT* adds W per predicted second to each motion's -log p");
}
inline double duration_weight_of(const Command& c) {
  if (!c.is_set("duration-weight")) return 0;
  const double w = c.real("duration-weight");
  if (constexpr double max = RiskAndDuration::max_per_second; !(w >= 0 && w <= max)) {
    c.fail("--duration-weight must be in [0, " + std::to_string(int(max)) + "], got " + c.text("duration-weight"));
  }
  return w;
}

inline void min_radius_option(Command& c) {
  c.option("min-radius", "M", "rover, RRT*: the rewiring radius never shrinks below M metres (default: the range,\n"
                              "rewiring within every motion the model estimates; 0: RRT*'s shrinking radius,\n"
                              "under which the tree stops growing once the radius falls below the 0.15 m\n"
                              "shortest motion)");
}
/// --min-radius, or the rover setups' own: the whole `range` (a larger floor would plan the same).
inline double min_radius_of(const Command& c, double range) {
  if (!c.is_set("min-radius")) return range;
  const double r = c.real("min-radius");
  if (!(r >= 0 && r <= range)) {
    std::ostringstream up_to;
    up_to << range;
    c.fail("--min-radius must be in [0, " + up_to.str() + "] metres (0 up to the range), got " + c.text("min-radius"));
  }
  return r;
}

inline Heightmap read_map(const Command& c) {
  return read_heightmap(c.text("map"), {.resolution = c.positive("resolution"), .height_scale = c.positive("height-scale")});
}

// "x,y" or "x,y,theta" as numbers; `what` names the option in errors.
inline std::vector<double> numbers(const Command& c, const std::string& option, std::size_t min_count, std::size_t max_count) {
  const std::string text = c.text(option);
  std::vector<double> values;
  for (const std::string& part : comma_separated(text)) {
    double v = 0;
    const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (ec != std::errc() || ptr != part.data() + part.size() || !std::isfinite(v)) {
      c.fail("--" + option + " needs finite numbers separated by commas, got '" + text + "'");
    }
    values.push_back(v);
  }
  if (values.size() < min_count || values.size() > max_count) {
    c.fail("--" + option + " needs " + (min_count == max_count ? std::to_string(min_count)
                                                              : std::to_string(min_count) + " or " + std::to_string(max_count)) +
           " comma-separated numbers, got '" + text + "'");
  }
  return values;
}

/// The shard i/n of --shard: 0 <= i < n.
inline std::pair<std::size_t, std::size_t> shard_of(const Command& c) {
  const std::string text = c.text("shard");
  const auto slash = text.find('/');
  std::size_t i = 0, n = 0;
  const auto parse = [&](std::string_view s, std::size_t& v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && end == s.data() + s.size() && !s.empty();
  };
  if (slash == std::string::npos || !parse(std::string_view(text).substr(0, slash), i) ||
      !parse(std::string_view(text).substr(slash + 1), n) || n == 0 || i >= n || n > 1'000'000) {
    c.fail("--shard needs i/n with 0 <= i < n <= 1000000, got '" + text + "'");
  }
  return {i, n};
}

}  // namespace lmp::cli
