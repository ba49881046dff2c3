// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// What lmp plan, lmp execute and the experiments share: maps, numbers, budgets and start
// noise from the options.

#include <nlohmann/json.hpp>

#include <charconv>
#include <limits>
#include <string>
#include <vector>

#include <lmp/experiment/start_noise.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/parallel.hpp>
#include <lmp/planner/budget.hpp>
#include <lmp/space/bounds.hpp>
#include <lmp/terrain/heightmap_io.hpp>

#include "cli.hpp"
#include "progress.hpp"

namespace lmp::cli {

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

/// The planning budget from --time (wall-clock seconds, 10 by default) and --iterations: with
/// both, whichever ends first; --iterations alone is the only limit, so that runs reproduce.
inline Budget planning_budget(const Command& c) {
  Budget b;
  if (c.is_set("iterations")) b.max_iterations = std::size_t(c.count("iterations", std::int64_t(1) << 40));
  if (!c.is_set("iterations") || c.is_set("time")) b.max_wall_seconds = c.positive("time");
  return b;
}

/// The iteration budget in a report: null when there is none.
inline nlohmann::json budget_iterations_json(const Budget& b) {
  return b.max_iterations == std::numeric_limits<std::size_t>::max() ? nlohmann::json(nullptr) : nlohmann::json(b.max_iterations);
}

inline Heightmap read_map(const Command& c) {
  return read_heightmap(c.text("map"), {.resolution = c.positive("resolution"), .height_scale = c.positive("height-scale")});
}

// "x,y" or "x,y,theta" as numbers; `what` names the option in errors.
inline std::vector<double> numbers(const Command& c, const std::string& option, std::size_t min_count, std::size_t max_count) {
  const std::string text = c.text(option);
  std::vector<double> values;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    double v = 0;
    const auto [ptr, ec] = std::from_chars(text.data() + begin, text.data() + end, v);
    if (ec != std::errc() || ptr != text.data() + end || !std::isfinite(v)) {
      c.fail("--" + option + " needs finite numbers separated by commas, got '" + text + "'");
    }
    values.push_back(v);
    begin = end + 1;
  }
  if (values.size() < min_count || values.size() > max_count) {
    c.fail("--" + option + " needs " + (min_count == max_count ? std::to_string(min_count)
                                                              : std::to_string(min_count) + " or " + std::to_string(max_count)) +
           " comma-separated numbers, got '" + text + "'");
  }
  return values;
}

/// Where rover plans may go: the map less RoverSetup::map_margin on every side.
inline Box<double, 2> rover_planning_box(const Heightmap& map) {
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(RoverSetup::map_margin);
  return {map.origin() + margin, map.origin() + map.extent() - margin};
}

}  // namespace lmp::cli
