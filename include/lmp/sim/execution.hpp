// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <vector>

#include <lmp/space/se2.hpp>

namespace lmp::sim {

/// What happened to one motion of a plan when it ran in a simulator.
struct SegmentRun {
  bool success = false;
  int failure = 0;  ///< why it failed: a number of the robot's failure names (sim::Failure for lmp's)
  double duration = 0;  ///< seconds (the rover's measured time; the diffdrive's until contact)
  Pose2<double> end;    ///< the pose it ended at
};

/// One execution of a plan: its motions in order, up to and including the first that failed
/// (the robot does not go on after a failure).
struct PlanRun {
  std::vector<SegmentRun> segments;
  std::size_t planned = 0;  ///< motions in the plan

  [[nodiscard]] bool success() const { return segments.size() == planned && (planned == 0 || segments.back().success); }
  [[nodiscard]] double duration() const {
    double t = 0;
    for (const auto& s : segments) t += s.duration;
    return t;
  }
};

}  // namespace lmp::sim
