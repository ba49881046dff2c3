// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// Where the rover can be spawned, the paper's rule for its path experiment's pairs. Needs
// MuJoCo, as sim/rover.hpp.

#include <Eigen/Core>
#include <numbers>
#include <string>

#include <lmp/error.hpp>
#include <lmp/experiment/pairs.hpp>
#include <lmp/sim/rover.hpp>

namespace lmp::experiment {

/// How far from level (degrees) the rover settles at a pair's start and at its goal, facing
/// the goal from the start at both (the experiment's start heading; without the trials' start
/// noise, so that the tilts belong to the pair).
struct SpawnTilts {
  double start = 0, goal = 0;
};

/// \throws lmp::Error naming the end that lies off the simulator's map.
inline SpawnTilts spawn_tilts(sim::RoverSimulator& simulator, const Eigen::Vector2d& start, const Eigen::Vector2d& goal) {
  const double heading = start_heading(start, goal);
  const auto tilt_at = [&](const Eigen::Vector2d& p, const std::string& end) {
    if (!simulator.map().contains(p.x(), p.y())) {
      throw Error("spawn: the pair's " + end + " (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ") lies off the map");
    }
    (void)simulator.settle({p.x(), p.y(), heading});
    return simulator.tilt() * 180 / std::numbers::pi;
  };
  return {tilt_at(start, "start"), tilt_at(goal, "goal")};
}

/// Whether a pair lies on spawnable ground: the rover settles within `max_tilt_degrees` of
/// level at both ends.
inline bool on_spawnable_ground(const SpawnTilts& t, double max_tilt_degrees = rover_spawn_max_tilt_degrees) {
  return t.start <= max_tilt_degrees && t.goal <= max_tilt_degrees;
}

}  // namespace lmp::experiment
