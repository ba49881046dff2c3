// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <concepts>
#include <cstddef>
#include <ranges>
#include <span>
#include <string_view>

#include <lmp/model/cnn_model.hpp>
#include <lmp/terrain/patch.hpp>

namespace lmp {

/// What a robot is to lmp: everything that collecting its data, training its network,
/// planning, writing its plan files and running its experiments need to know, in one type.
/// lmp's own robots are RoverSetup and DiffDriveSetup (lmp/robots/); a user's robot is a struct
/// of the same members (examples/05_custom_robot.cpp) and needs no change to the library.
///
/// - `name`: how datasets and plan files name the robot;
/// - `Net`, `Model`, `Space`: its network, its model adapter and the space it plans in;
/// - `geometry`: how its patches are cut; `tau`, `goal_tolerance`: how it plans;
/// - `state_fields`: the names of a state's values in plan files (e.g. x, y, theta);
/// - `motion_values`, `motion_meaning`: how many numbers a recorded motion holds and what
///   they are (a target, a control); `network_motion` turns them into the network's input,
///   the same encoding as the Model's, so that a trained network plans with what it learned;
/// - `regression_meaning`, `regression_on_failure`: what the network's regression output is
///   (a duration, a distance) and whether failed motions have one;
/// - `failure_names`: why its motions fail, by the numbers datasets store (0: none);
/// - `mirror_symmetric`: whether the robot meets the mirror image of a terrain as it meets the
///   terrain (then `mirror` maps a network motion to its mirror image, and training may add
///   mirrored motions).
///
/// Optional: `training` (TrainingDefaults) and `training_motion_scale` (the factors by which
/// training scales the motion inputs, written into the weight file; see
/// nn::LocalMotionNet::motion_scale).
template <class S>
concept RobotSetup = requires(std::span<const double> recorded) {
  requires PatchNetwork<typename S::Net>;
  typename S::Model;
  requires ConfigurationSpace<typename S::Space>;
  { S::name } -> std::convertible_to<std::string_view>;
  { S::geometry } -> std::convertible_to<PatchGeometry>;
  { S::tau } -> std::convertible_to<double>;
  { S::goal_tolerance } -> std::convertible_to<double>;
  requires std::ranges::range<decltype(S::state_fields)>;
  { S::motion_values } -> std::convertible_to<std::size_t>;
  { S::motion_meaning } -> std::convertible_to<std::string_view>;
  { S::regression_meaning } -> std::convertible_to<std::string_view>;
  { S::regression_on_failure } -> std::convertible_to<bool>;
  requires std::ranges::range<decltype(S::failure_names)>;
  { S::mirror_symmetric } -> std::convertible_to<bool>;
  { S::network_motion(recorded) } -> std::same_as<typename S::Net::Motion>;
} && (!S::mirror_symmetric || requires(const typename S::Net::Motion& m) {
  { S::mirror(m) } -> std::same_as<typename S::Net::Motion>;
});

/// Training defaults a setup may give as `static constexpr TrainingDefaults training`.
struct TrainingDefaults {
  /// The weight of the regression's squared error in the loss: about 1 / its variance, so that
  /// it does not swamp the cross-entropy.
  double regression_weight = 1.0;
};

/// The setup's training defaults, or TrainingDefaults{} if it gives none.
template <class S>
constexpr TrainingDefaults training_defaults() {
  if constexpr (requires { S::training; }) {
    return S::training;
  } else {
    return {};
  }
}

}  // namespace lmp
