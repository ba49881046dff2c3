// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include <lmp/sim/tracking.hpp>

namespace {
using lmp::Pose2;
using lmp::Twist;

// An empty 5 m map at 0.625 cm, a wall 5 cm high across y = 3.5 if `wall`.
lmp::Heightmap map_with(bool wall) {
  lmp::HeightArray h = lmp::HeightArray::Zero(800, 800);
  if (wall) h.middleRows(560, 8).setConstant(0.05f);
  return lmp::Heightmap(std::move(h), 0.00625);
}

// A plan of 12 one-second motions: ahead, left and right arcs, backing up, a turn in place.
std::vector<Twist> plan() {
  std::vector<Twist> u;
  for (int k = 0; k < 12; ++k) u.push_back({k == 9 ? -0.08 : k == 10 ? 0.0 : 0.08, k % 3 == 0 ? 0.0 : k % 3 == 1 ? 0.4 : -0.3});
  return u;
}

// The plan's poses by exact arcs: the oracle of where the robot should be.
std::vector<Pose2<double>> planned_poses(const Pose2<double>& start, const std::vector<Twist>& u) {
  std::vector<Pose2<double>> q{start};
  for (const Twist& t : u) q.push_back(lmp::unicycle_arc(q.back(), t, 1.0));
  return q;
}

double position_error(const Pose2<double>& a, const Pose2<double>& b) { return (a.position() - b.position()).norm(); }
}  // namespace

TEST_CASE("tracking: from the plan's own start, the robot follows the plan's exact arcs") {
  const auto map = map_with(false);
  const lmp::sim::DiffDriveSimulator sim(map);
  const Pose2<double> start{2.0, 1.5, 0.3};
  const auto u = plan();
  const auto poses = planned_poses(start, u);
  const auto run = lmp::sim::execute_tracking(sim, start, start, u, 1.0);
  REQUIRE(run.success());
  REQUIRE(run.segments.size() == u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    CAPTURE(k);
    CHECK(position_error(run.segments[k].end, poses[k + 1]) < 1e-9);
    CHECK(std::abs(lmp::angle_difference(run.segments[k].end.theta, poses[k + 1].theta)) < 1e-9);
  }
}

TEST_CASE("tracking: a 2 mm / 1 degree start error dies out, where open-loop replay keeps it") {
  const auto map = map_with(false);
  const lmp::sim::DiffDriveSimulator sim(map);
  const Pose2<double> planned{2.0, 1.5, 0.3}, real{2.002, 1.498, 0.3 + M_PI / 180};
  const auto u = plan();
  const auto goal = planned_poses(planned, u).back();
  const auto tracked = lmp::sim::execute_tracking(sim, real, planned, u, 1.0);
  const auto replayed = lmp::sim::execute_controls(sim, real, u, 1.0);
  REQUIRE(tracked.success());
  REQUIRE(replayed.success());
  CHECK(position_error(tracked.segments.back().end, goal) < 5e-4);
  CHECK(std::abs(lmp::angle_difference(tracked.segments.back().end.theta, goal.theta)) < 0.2 * M_PI / 180);
  CHECK(position_error(replayed.segments.back().end, goal) > 5e-3);  // 1 degree over 0.8 m of driving
}

TEST_CASE("tracking: a plan into a wall fails in the motion that touches it") {
  const auto map = map_with(true);
  const lmp::sim::DiffDriveSimulator sim(map);
  const Pose2<double> start{2.0, 2.9, M_PI / 2};  // the wall starts at y = 3.5; the body's front at +5.5 cm
  const std::vector<Twist> u(10, Twist{0.08, 0.0});
  const auto run = lmp::sim::execute_tracking(sim, start, start, u, 1.0);
  CHECK_FALSE(run.success());
  REQUIRE(run.segments.size() == 7);  // 0.545 m to go: the 7th second touches
  CHECK(run.segments.back().failure == int(lmp::sim::Failure::contact));
  CHECK(run.segments.back().duration == doctest::Approx(0.8).epsilon(0.1));
  CHECK(run.segments[5].success);
  CHECK_THROWS_AS(lmp::sim::execute_tracking(sim, start, start, u, 0.0), lmp::Error);
}
