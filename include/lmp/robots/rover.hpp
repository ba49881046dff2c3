// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string_view>
#include <type_traits>

#include <lmp/model/cnn_model.hpp>
#include <lmp/model/encodings.hpp>
#include <lmp/model/setup.hpp>
#include <lmp/nn/architectures.hpp>
#include <lmp/sim/failure.hpp>
#include <lmp/space/bounds.hpp>
#include <lmp/space/r2.hpp>
#include <lmp/space/se2.hpp>
#include <lmp/space/travel_heading.hpp>
#include <lmp/terrain/patch.hpp>

namespace lmp {

/// Setup A: a skid-steer rover on rough terrain, planning over positions with a fixed heading
/// (Guzzi et al. 2020, Sec. V-A): 100 x 100 patches at 2 cm with the centre height subtracted,
/// RRT* with range 0.45 m, edges feasible above tau = 0.5, goals within 0.3 m.
struct RoverSetup {
  static constexpr std::string_view name = "rover";
  using Net = nn::RoverNet<float>;
  using Model = CnnModel<Net, FixedHeadingTargets>;
  using Space = R2Space<double>;
  static constexpr PatchGeometry geometry{.resolution = 0.02, .subtract_centre_height = true};
  static constexpr double range = 0.45;
  static constexpr double tau = 0.5;
  static constexpr double goal_tolerance = 0.3;
  /// RRT* rewires within the whole range (RrtStarParams::min_radius). Its shrinking radius would
  /// fall below the model's shortest motion (0.15 m) at 47,896 nodes (gamma 10), where the tree
  /// stops growing, and before that it holds the motions short, which the survival risk, charged
  /// per motion, pays for.
  static constexpr double min_radius = range;
  /// Plans keep this far inside the map: the data never had the rover nearer the edge, and
  /// patches there would show the unknown beyond it.
  static constexpr double map_margin = 0.7;
  /// Plan files hold each waypoint with the heading it is planned at (the fixed one, or the
  /// heading of arrival in RoverSe2Setup).
  static constexpr std::array<std::string_view, 3> state_fields{"x", "y", "theta"};

  static constexpr std::size_t motion_values = 2;
  static constexpr std::string_view motion_meaning = "target x forward, y left (m, robot frame)";
  static constexpr std::string_view regression_meaning = "duration (s), 0 on failure";
  static constexpr bool regression_on_failure = false;  // a failed motion has no duration
  static constexpr auto failure_names = sim::failure_names;  // MuJoCo's: stuck, flipped, timeout, off_map
  static constexpr bool mirror_symmetric = true;

  static Net::Motion network_motion(std::span<const double> target) { return {float(target[0]), float(target[1])}; }
  static Net::Motion mirror(const Net::Motion& target) { return {target[0], -target[1]}; }  // y is left

  /// Durations (mean 4 s, standard deviation 1.8 s in data/rover) weigh 1/4 in the loss.
  static constexpr TrainingDefaults training{.regression_weight = 0.25};
};

static_assert(RobotSetup<RoverSetup>);
static_assert(RoverSetup::min_radius > FixedHeadingTargets{}.min_range && RoverSetup::min_radius > PoseTargets{}.min_range,
              "RRT* must rewire beyond the shortest motion the model estimates, or its tree stops growing");

/// Setup A over SE(2), beyond the paper: every state carries the heading the rover arrives with,
/// the direction of travel from the state before (it turns in place, then drives straight:
/// sim::RoverSteering::along_line), and the motion from q is estimated from q's own pose. The
/// network, patches, tau and ranges are RoverSetup's.
struct RoverSe2Setup : RoverSetup {
  static constexpr std::string_view name = "rover-se2";
  using Model = CnnModel<Net, PoseTargets>;
  using Space = TravelHeadingSpace<double>;
};

static_assert(RobotSetup<RoverSe2Setup>);

/// RoverSe2Setup with the wider nn::RoverNetWide, to measure what capacity buys (`lmp train
/// --architecture RoverNetWide` on rover-se2 data; `lmp eval` reads the architecture from the
/// weights). Its data, patches and motions are RoverSe2Setup's (RobotSetup checks that the
/// inherited motion functions give this network's motions).
struct RoverSe2WideSetup : RoverSe2Setup {
  using Net = nn::RoverNetWide<float>;
  using Model = CnnModel<Net, PoseTargets>;
};

static_assert(RobotSetup<RoverSe2WideSetup>);

/// RoverSe2Setup with nn::RoverNetBigHead (`lmp train --architecture RoverNetBigHead`).
struct RoverSe2BigHeadSetup : RoverSe2Setup {
  using Net = nn::RoverNetBigHead<float>;
  using Model = CnnModel<Net, PoseTargets>;
};

static_assert(RobotSetup<RoverSe2BigHeadSetup>);

/// Where rover plans may go: the map less RoverSetup::map_margin on every side.
inline Box<double, 2> rover_planning_box(const Heightmap& map) {
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(RoverSetup::map_margin);
  return {map.origin() + margin, map.origin() + map.extent() - margin};
}

/// A rover setup's model of `net` on `map`: RoverSe2Setup's estimates each motion from its
/// start pose, RoverSetup's every motion at the fixed `heading`.
template <class Setup>
typename Setup::Model rover_model(std::shared_ptr<const typename Setup::Net> net, std::shared_ptr<const Heightmap> map,
                                  double heading) {
  if constexpr (std::is_same_v<typename Setup::Space::State, Pose2<double>>) {
    return typename Setup::Model(std::move(net), std::move(map), Setup::geometry);
  } else {
    return typename Setup::Model(std::move(net), std::move(map), Setup::geometry, {.heading = heading});
  }
}

/// A rover pose as a state of its planning space (RoverSe2Setup: the pose itself; RoverSetup:
/// its position), and back, a position being planned at the fixed `heading`.
template <class State>
State rover_state(const Pose2<double>& pose) {
  if constexpr (std::is_same_v<State, Pose2<double>>) {
    return pose;
  } else {
    return pose.position();
  }
}
template <class State>
Pose2<double> rover_pose(const State& state, double heading) {
  if constexpr (std::is_same_v<State, Pose2<double>>) {
    return state;
  } else {
    return {state.x(), state.y(), heading};
  }
}

}  // namespace lmp
