// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <lmp/random.hpp>
#include <lmp/space/se2.hpp>
#include <lmp/space/so2.hpp>

namespace lmp::experiment {

/// How far each run's start is moved from the plan's start, uniformly in each coordinate, so
/// that runs of one plan differ as a real robot's would.
struct StartNoise {
  double position = 0;  ///< +- metres in x and in y
  double heading = 0;   ///< +- radians
};

/// lmp's defaults: 2 cm and 2 degrees for the rover (it settles where it is put), 2 mm and
/// 1 degree for the differential drive.
inline constexpr StartNoise rover_start_noise{0.02, 0.035};
inline constexpr StartNoise diffdrive_start_noise{0.002, 0.0175};

inline Pose2<double> jittered(const Pose2<double>& q, const StartNoise& noise, Rng& rng) {
  return {q.x + uniform(rng, -noise.position, noise.position), q.y + uniform(rng, -noise.position, noise.position),
          wrap_angle(q.theta + uniform(rng, -noise.heading, noise.heading))};
}

}  // namespace lmp::experiment
