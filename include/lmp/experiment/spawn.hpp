// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// Where the rover can be spawned, the paper's rule for its path experiment's pairs. Needs
// MuJoCo, as sim/rover.hpp.

#include <Eigen/Core>
#include <numbers>

#include <lmp/experiment/pairs.hpp>
#include <lmp/sim/rover.hpp>

namespace lmp::experiment {

/// The paper kept only the start/goal pairs where its robot could be spawned (Guzzi et al.
/// 2020, Sec. V-A: the green areas of Fig. 8). The rover's counterpart: put down there, it
/// settles within this many degrees of level. 20 degrees is the side slope the rover still
/// drives along (it does at 20-25, rolls at 40-50); a rover put down on the rim of a hole leans
/// further, into it.
inline constexpr double rover_spawn_max_tilt_degrees = 20;

/// How far from level (degrees) the rover settles at a pair's start and at its goal, facing
/// the goal from the start at both (the experiment's start heading).
struct SpawnTilts {
  double start = 0, goal = 0;
};

/// \throws lmp::Error if the start or the goal lies off the simulator's map.
inline SpawnTilts spawn_tilts(sim::RoverSimulator& simulator, const Eigen::Vector2d& start, const Eigen::Vector2d& goal) {
  const double heading = start_heading(start, goal);
  const auto tilt_at = [&](const Eigen::Vector2d& p) {
    (void)simulator.settle({p.x(), p.y(), heading});
    return simulator.tilt() * 180 / std::numbers::pi;
  };
  const double at_start = tilt_at(start);
  return {at_start, tilt_at(goal)};
}

/// Whether a pair lies on spawnable ground: the rover settles within `max_tilt_degrees` of
/// level at both ends.
inline bool on_spawnable_ground(const SpawnTilts& t, double max_tilt_degrees = rover_spawn_max_tilt_degrees) {
  return t.start <= max_tilt_degrees && t.goal <= max_tilt_degrees;
}

}  // namespace lmp::experiment
