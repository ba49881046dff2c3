// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include <lmp/io/png.hpp>
#include <lmp/space/se2.hpp>
#include <lmp/space/so2.hpp>
#include <lmp/terrain/heightmap.hpp>
#include <lmp/viz/hillshade.hpp>
#include <lmp/viz/plan_picture.hpp>

namespace lmp::experiment {

/// One plan through a door (Guzzi et al. 2020, Sec. V-B) and how its runs went.
struct DoorTrial {
  bool solved = false;
  double predicted = 0;  ///< the product of the path's p
  std::size_t runs = 0, successes = 0;
  std::optional<double> left_offset;  ///< where it crosses the door's line: its centre's offset to the robot's left (m)
  std::vector<Pose2<double>> states;

  [[nodiscard]] double observed() const { return runs ? double(successes) / double(runs) : 0.0; }
};

/// Where the path first crosses the line y = door.y, interpolated along the chord of the edge:
/// the crossing's offset from door.x towards the robot's own left (it may pass backwards).
inline std::optional<double> left_offset_at_door(const std::vector<Pose2<double>>& states, const Eigen::Vector2d& door) {
  for (std::size_t k = 0; k + 1 < states.size(); ++k) {
    const auto &a = states[k], &b = states[k + 1];
    if ((a.y - door.y()) * (b.y - door.y()) > 0 || a.y == b.y) continue;
    const double t = (door.y() - a.y) / (b.y - a.y);
    const double x = a.x + t * (b.x - a.x), heading = a.theta + t * angle_difference(a.theta, b.theta);
    return -(x - door.x()) * std::sin(heading);  // (x - door_x, 0) . (-sin theta, cos theta)
  }
  return std::nullopt;
}

/// The trial of a plan through the door at `door` (its centre): `runs` executions, run k by
/// `run_once(k)` (true if it succeeded), if the plan is solved.
template <class PlanT, class RunOnce>
DoorTrial door_trial(const PlanT& plan, const Eigen::Vector2d& door, std::size_t runs, RunOnce run_once) {
  DoorTrial t;
  t.solved = plan.solved;
  if (!plan.solved) return t;
  t.predicted = plan.success_probability();
  t.states = plan.states;
  t.left_offset = left_offset_at_door(plan.states, door);
  t.runs = runs;
  for (std::size_t k = 0; k < runs; ++k) t.successes += run_once(k);
  return t;
}

/// The door experiment's figures over its trials.
struct DoorReport {
  std::size_t plans = 0, solved = 0;
  double mean_predicted = 0;  ///< over solved plans
  double observed = 0;        ///< the share of all runs of solved plans that succeeded
  std::size_t through_door = 0, left_of_centre = 0;
};

inline DoorReport summarise(const std::vector<DoorTrial>& trials) {
  DoorReport r{.plans = trials.size()};
  std::size_t runs = 0, successes = 0;
  for (const auto& t : trials) {
    if (!t.solved) continue;
    ++r.solved;
    r.mean_predicted += t.predicted;
    runs += t.runs, successes += t.successes;
    if (t.left_offset) ++r.through_door, r.left_of_centre += *t.left_offset > 0;
  }
  if (r.solved) r.mean_predicted /= double(r.solved);
  r.observed = runs ? double(successes) / double(runs) : 0.0;
  return r;
}

/// Every solved plan over the map, coloured by its observed success.
inline Image door_picture(const std::vector<DoorTrial>& trials, const Heightmap& map) {
  MapCanvas canvas(map, hillshade(map));
  for (const auto& t : trials) {
    for (std::size_t k = 0; t.solved && k + 1 < t.states.size(); ++k) {
      canvas.line(t.states[k].position(), t.states[k + 1].position(), probability_colour(t.observed()), 2, 0.8);
    }
  }
  return canvas.image();
}

}  // namespace lmp::experiment
