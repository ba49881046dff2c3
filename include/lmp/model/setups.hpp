// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <lmp/model/cnn_model.hpp>
#include <lmp/nn/architectures.hpp>
#include <lmp/space/r2.hpp>
#include <lmp/space/unicycle.hpp>
#include <lmp/terrain/patch.hpp>

namespace lmp {

/// Setup A: a skid-steer rover on rough terrain, planning over positions with a fixed heading
/// (Guzzi et al. 2020, Sec. V-A): 100 x 100 patches at 2 cm with the centre height subtracted,
/// RRT* with range 0.45 m, edges feasible above tau = 0.5, goals within 0.3 m.
struct RoverSetup {
  using Net = nn::RoverNet<float>;
  using Model = CnnModel<Net, FixedHeadingTargets>;
  using Space = R2Space<double>;
  static constexpr PatchGeometry geometry{.resolution = 0.02, .subtract_centre_height = true};
  static constexpr double range = 0.45;
  static constexpr double tau = 0.5;
  static constexpr double goal_tolerance = 0.3;
  /// Plans keep this far inside the map: the data never had the rover nearer the edge, and
  /// patches there would show the unknown beyond it.
  static constexpr double map_margin = 0.7;
  /// Training: durations (mean 4 s, standard deviation 1.8 s in data/rover) weigh 1/4 in the
  /// loss, about 1/variance, so that their squared error (s^2) does not swamp the cross-entropy.
  static constexpr double regression_weight = 0.25;
  static constexpr bool mirror_symmetric = true;  ///< train on mirrored motions too
};

/// Setup B: a differential-drive robot with an arm it does not know about, planning over SE(2)
/// with unicycle controls held 1 s (Sec. V-B): 80 x 80 patches at 0.625 cm of raw heights, SST
/// with one unit of cost per edge, edges feasible above tau = 0.98. Poses are compared with a
/// heading weight of 0.5 m/rad, as OMPL's SE(2) weighs SO(2).
struct DiffDriveSetup {
  using Net = nn::DiffDriveNet<float>;
  using Model = CnnModel<Net, UnicycleControls>;
  using System = UnicycleSystem;
  using Space = UnicycleSystem::Space;
  static constexpr PatchGeometry geometry{.resolution = 0.00625, .subtract_centre_height = false};
  static constexpr double tau = 0.98;
  static constexpr double heading_weight = 0.5;
  static constexpr double goal_tolerance = 0.1;
  static constexpr double regression_weight = 1.0;  ///< distances in metres, as the paper: 1:1
  static constexpr bool mirror_symmetric = false;   ///< the arm is on the right
};

}  // namespace lmp
