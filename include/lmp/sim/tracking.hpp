// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/sim/diffdrive.hpp>
#include <lmp/sim/execution.hpp>
#include <lmp/sim/failure.hpp>
#include <lmp/space/se2.hpp>
#include <lmp/space/so2.hpp>
#include <lmp/space/unicycle.hpp>

namespace lmp::sim {

/// A feedback controller that tracks a planned unicycle trajectory (Kanayama et al. 1990): with
/// the error of the reference pose in the robot's frame (e_x ahead, e_y left, e_theta),
///   v     = v_r cos e_theta + k_x e_x
///   omega = omega_r + v_r k_y e_y + max(|v_r|, v_min) k_theta sin e_theta,
/// both clamped to the limits. |v_r| in the heading term keeps it stabilising when the plan backs
/// up. The defaults settle a 2 mm / 1 degree start error in about 2 s at the plan's 8 cm/s.
struct TrackingController {
  double k_x = 2.0;        ///< 1/s
  double k_y = 350.0;      ///< 1/m^2
  double k_theta = 25.0;   ///< 1/m
  double v_min = 0.02;     ///< m/s: the heading term's least speed (turns in place keep a heading gain)
  double max_speed = 0.12;      ///< m/s
  double max_turn_rate = 1.0;   ///< rad/s
  double rate = 20;        ///< Hz: control updates

  [[nodiscard]] Twist operator()(const Pose2<double>& q, const Pose2<double>& reference, const Twist& planned) const {
    const double c = std::cos(q.theta), s = std::sin(q.theta);
    const double dx = reference.x - q.x, dy = reference.y - q.y;
    const double ex = c * dx + s * dy, ey = -s * dx + c * dy, etheta = angle_difference(q.theta, reference.theta);
    const double v = planned.v * std::cos(etheta) + k_x * ex;
    const double omega = planned.omega + planned.v * k_y * ey + std::max(std::abs(planned.v), v_min) * k_theta * std::sin(etheta);
    return {std::clamp(v, -max_speed, max_speed), std::clamp(omega, -max_turn_rate, max_turn_rate)};
  }
};

/// Runs a plan as a localised robot would: from `start` (where the robot really is), it tracks
/// the trajectory that the plan's controls (each held `duration` seconds) drive from the plan's
/// own start `planned_start`, with `controller`, stopping at the first motion that touches an
/// obstacle. The controller sees the robot's true pose (perfect localisation). Motion k is the
/// plan's k-th second of driving: its end is where the robot is then.
/// \throws lmp::Error for a non-positive duration or control rate.
inline PlanRun execute_tracking(const DiffDriveSimulator& simulator, const Pose2<double>& start,
                                const Pose2<double>& planned_start, const std::vector<Twist>& controls, double duration,
                                const TrackingController& controller = {}) {
  if (!(duration > 0) || !(controller.rate > 0) || !std::isfinite(duration * controller.rate)) {
    throw Error("tracking: the duration and the control rate must be positive");
  }
  const int updates = std::max(1, int(std::lround(duration * controller.rate)));
  const double dt = duration / updates;
  PlanRun run;
  run.planned = controls.size();
  Pose2<double> q = start, planned = planned_start;
  for (const Twist& u : controls) {
    if (simulator.collides(q)) {
      run.segments.push_back({false, int(Failure::contact), 0, q});
      break;
    }
    SegmentRun segment{.success = true, .failure = int(Failure::none), .duration = duration, .end = q};
    for (int k = 0; k < updates && segment.success; ++k) {
      const Pose2<double> reference = unicycle_arc(planned, u, k * dt);
      const MotionOutcome o = simulator.simulate(q, controller(q, reference, u), dt);
      q = o.end;
      if (!o.success) segment = {false, int(Failure::contact), k * dt + o.contact_time, q};
    }
    segment.end = q;
    run.segments.push_back(segment);
    if (!segment.success) break;
    planned = unicycle_arc(planned, u, duration);
  }
  return run;
}

}  // namespace lmp::sim
