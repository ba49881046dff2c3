// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <cmath>

#include <lmp/space/se2.hpp>
#include <lmp/space/unicycle.hpp>

namespace lmp {

namespace detail {
/// The displacement d in the frame of a robot heading `heading` (x forward, y left).
inline Eigen::Vector2d in_robot_frame(const Eigen::Vector2d& d, double heading) {
  const double c = std::cos(heading), s = std::sin(heading);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}
}  // namespace detail

/// Motions as relative targets for planning over positions with the heading held fixed (the
/// rover setup, Guzzi et al. 2020 Sec. V-A): the motion from q1 to q2 is encoded as the target
/// (x forward, y left) in metres in the robot frame at `heading`. Targets nearer than
/// min_range or farther than max_range are outside what the data holds: infeasible.
struct FixedHeadingTargets {
  using State = Eigen::Vector2d;
  using Motion = Eigen::Vector2d;
  double heading = 0;
  double min_range = 0.15;
  double max_range = 0.5;

  [[nodiscard]] Pose2<double> pose(const State& q) const { return {q.x(), q.y(), heading}; }
  [[nodiscard]] bool in_range(const State& q1, const Motion& q2) const {
    const double d = (q2 - q1).norm();
    return d >= min_range && d <= max_range;
  }
  [[nodiscard]] Eigen::Vector2d encode(const State& q1, const Motion& q2) const {
    return detail::in_robot_frame(q2 - q1, heading);
  }
};

/// Motions as relative targets from the pose the robot is in (the SE(2) rover): the motion from
/// q1 to q2 is encoded as q2's position (x forward, y left) in metres in q1's own frame, and the
/// patch is cut at q1's position and heading; q2's heading plays no part. Targets nearer than
/// min_range or farther than max_range are outside what the data holds: infeasible.
struct PoseTargets {
  using State = Pose2<double>;
  using Motion = Pose2<double>;
  double min_range = 0.15;
  double max_range = 0.5;

  [[nodiscard]] Pose2<double> pose(const State& q) const { return q; }
  [[nodiscard]] bool in_range(const State& q1, const Motion& q2) const {
    const double d = (q2.position() - q1.position()).norm();
    return d >= min_range && d <= max_range;
  }
  [[nodiscard]] Eigen::Vector2d encode(const State& q1, const Motion& q2) const {
    return detail::in_robot_frame(q2.position() - q1.position(), q1.theta);
  }
};

/// Motions as unicycle controls held for a fixed time (the differential-drive setup, Sec. V-B),
/// encoded as (v in m/s, omega in rad/s), the published network's inputs; what the weights
/// make of them is theirs (nn::LocalMotionNet::motion_scale, from the weight file). Controls
/// beyond the limits the data was collected with are infeasible.
struct UnicycleControls {
  using State = Pose2<double>;
  using Motion = Twist;
  UnicycleLimits limits{};

  [[nodiscard]] Pose2<double> pose(const State& q) const { return q; }
  [[nodiscard]] bool in_range(const State&, const Motion& u) const {
    return std::abs(u.v) <= limits.speed * (1 + 1e-12) && std::abs(u.omega) <= limits.max_turn_rate * (1 + 1e-12);
  }
  [[nodiscard]] Eigen::Vector2d encode(const State&, const Motion& u) const { return {u.v, u.omega}; }
};

}  // namespace lmp
