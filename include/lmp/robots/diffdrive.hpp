// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <array>
#include <span>
#include <string_view>

#include <lmp/model/cnn_model.hpp>
#include <lmp/model/encodings.hpp>
#include <lmp/model/setup.hpp>
#include <lmp/nn/architectures.hpp>
#include <lmp/sim/failure.hpp>
#include <lmp/space/unicycle.hpp>
#include <lmp/terrain/patch.hpp>

namespace lmp {

/// Setup B: a differential-drive robot with an arm it does not know about, planning over SE(2)
/// with unicycle controls held 1 s (Sec. V-B): 80 x 80 patches at 0.625 cm of raw heights, SST
/// with one unit of cost per edge, edges feasible above tau = 0.98. Poses are compared with a
/// heading weight of 0.5 m/rad, as OMPL's SE(2) weighs SO(2).
struct DiffDriveSetup {
  static constexpr std::string_view name = "diffdrive";
  using Net = nn::DiffDriveNet<float>;
  using Model = CnnModel<Net, UnicycleControls>;
  using System = UnicycleSystem;
  using Space = UnicycleSystem::Space;
  static constexpr PatchGeometry geometry{.resolution = 0.00625, .subtract_centre_height = false};
  static constexpr double tau = 0.98;
  static constexpr double heading_weight = 0.5;
  static constexpr double goal_tolerance = 0.1;
  static constexpr std::array<std::string_view, 3> state_fields{"x", "y", "theta"};
  /// Plan files hold each edge's control under these names.
  static constexpr std::array<std::string_view, 2> control_fields{"v", "omega"};

  static constexpr std::size_t motion_values = 2;
  static constexpr std::string_view motion_meaning = "v (m/s), omega (rad/s)";
  static constexpr std::string_view regression_meaning = "distance travelled (m)";
  static constexpr bool regression_on_failure = true;  // the distance up to the contact
  static constexpr auto failure_names = sim::failure_names;  // the kinematic simulator's: contact
  static constexpr bool mirror_symmetric = false;  ///< the arm is on the right

  static Net::Motion network_motion(std::span<const double> control) {
    return UnicycleControls{}.encode({}, Twist{control[0], control[1]}).cast<float>();
  }
  /// lmp trains on v / 0.08 m/s, of the order of omega, and writes that into the weight file's
  /// metadata (nn::LocalMotionNet::motion_scale); the published model takes v as it is.
  static constexpr std::array<double, 2> training_motion_scale{1 / 0.08, 1.0};
  // Distances in metres, as the paper: regression and cross-entropy weigh 1:1 (the default).
};

static_assert(RobotSetup<DiffDriveSetup>);

}  // namespace lmp
