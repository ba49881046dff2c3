// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// The MuJoCo rover: plausible behaviour on flat ground, steps and side slopes, and determinism.
// Built only when MuJoCo is found (its own executable: only this test links MuJoCo).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <lmp/experiment/spawn.hpp>
#include <lmp/random.hpp>
#include <lmp/sim/rover.hpp>

namespace {
// A 5 m x 5 m map at 2 cm whose height is f(x, y).
template <class F>
lmp::Heightmap map_of(F f) {
  lmp::HeightArray h(250, 250);
  for (int r = 0; r < 250; ++r) {
    for (int c = 0; c < 250; ++c) h(r, c) = float(f((c + 0.5) * 0.02, (r + 0.5) * 0.02));
  }
  return lmp::Heightmap(std::move(h), 0.02);
}
// One motion from a settled pose to a target `d` metres away at angle `a` in the robot frame.
lmp::sim::RoverOutcome motion(lmp::sim::RoverSimulator& sim, lmp::Pose2<double> q, double d, double a) {
  const auto s = sim.settle(q);
  return sim.drive_to(s.position() + d * Eigen::Vector2d(std::cos(s.theta + a), std::sin(s.theta + a)));
}
}  // namespace

TEST_CASE("rover: at least 95% of random motions on flat ground succeed, within the timeout") {
  const auto flat = map_of([](double, double) { return 0.0; });
  lmp::sim::RoverSimulator sim(flat);
  lmp::Rng rng(1);
  int successes = 0;
  for (int i = 0; i < 20; ++i) {
    const auto o = motion(sim, {lmp::uniform(rng, 1, 4), lmp::uniform(rng, 1, 4), lmp::uniform(rng, -3, 3)},
                          lmp::uniform(rng, 0.15, 0.5), lmp::uniform(rng, -3, 3));
    successes += o.success;
    if (o.success) CHECK(o.duration > 0.3);
    CHECK(o.duration < 10.01);
  }
  CHECK(successes >= 19);
}

TEST_CASE("rover: a 3 cm step is climbed, a 15 cm step (above the wheel radius) is not") {
  for (const double step : {0.03, 0.15}) {
    CAPTURE(step);
    const auto map = map_of([&](double x, double) { return x >= 2.6 ? step : 0.0; });
    lmp::sim::RoverSimulator sim(map);
    const auto o = motion(sim, {2.25, 2.5, 0}, 0.5, 0);  // the front wheels start 0.1 m before the step
    CHECK(o.success == (step < 0.1));
    if (!o.success) CHECK((o.failure == lmp::sim::Failure::stuck || o.failure == lmp::sim::Failure::timeout));
  }
}

TEST_CASE("rover: driving along a 10 degree side slope works; a 45 degree side slope fails") {
  for (const double degrees : {10.0, 45.0}) {
    CAPTURE(degrees);
    const double slope = std::tan(degrees * M_PI / 180);
    const auto map = map_of([&](double, double y) { return slope * y; });
    lmp::sim::RoverSimulator sim(map);
    const auto o = motion(sim, {2.5, 2.5, 0}, 0.4, 0);  // along x: the slope is on the rover's side
    CHECK(o.success == (degrees < 20));
  }
}

TEST_CASE("rover: the same start and target give the same outcome; off-map starts are refused") {
  const auto map = map_of([](double x, double y) { return 0.05 * std::sin(3 * x) * std::cos(2 * y); });
  lmp::sim::RoverSimulator a(map), b(map);
  const auto oa = motion(a, {2, 2, 0.3}, 0.4, 1.0), ob = motion(b, {2, 2, 0.3}, 0.4, 1.0);
  CHECK(oa.success == ob.success);
  CHECK(oa.duration == ob.duration);
  CHECK(oa.end == ob.end);
  CHECK_THROWS_AS((void)a.settle({-1, 2, 0}), lmp::Error);
}

TEST_CASE("rover spawn: put down on a plane, it settles at the plane's angle, whatever its heading; pairs beyond 20 degrees are not spawnable") {
  for (const double degrees : {0.0, 10.0, 30.0}) {
    CAPTURE(degrees);
    const double slope = std::tan(degrees * M_PI / 180);
    const auto map = map_of([&](double x, double y) { return slope * (0.6 * x + 0.8 * y); });
    lmp::sim::RoverSimulator sim(map);
    for (const double heading : {0.0, 1.0, 2.5}) {
      (void)sim.settle({2.5, 2.5, heading});
      CHECK(std::abs(sim.tilt() * 180 / M_PI - degrees) < 1.0);  // its up axis is the plane's normal
    }
    const auto tilts = lmp::experiment::spawn_tilts(sim, {1.5, 1.5}, {3.5, 3});
    CHECK(std::abs(tilts.start - degrees) < 1.0);
    CHECK(std::abs(tilts.goal - degrees) < 1.0);
    CHECK(lmp::experiment::on_spawnable_ground(tilts) == (degrees < 20));
  }
  // Either end alone decides: a goal on the rim of a 0.18 m hole (the rover leans into it).
  const auto holed = map_of([](double x, double y) { return std::hypot(x - 3.6, y - 2.5) < 0.3 ? -0.18 : 0.0; });
  lmp::sim::RoverSimulator sim(holed);
  const auto tilts = lmp::experiment::spawn_tilts(sim, {1, 2.5}, {3.4, 2.5});  // the front wheels over the hole
  CHECK(tilts.start < 0.5);
  CHECK(tilts.goal > 20);
  CHECK_FALSE(lmp::experiment::on_spawnable_ground(tilts));
  CHECK_FALSE(lmp::experiment::on_spawnable_ground({tilts.goal, tilts.start}));  // the start alone too steep
  CHECK(lmp::experiment::on_spawnable_ground(tilts, 90));
  CHECK_THROWS_WITH_AS((void)lmp::experiment::spawn_tilts(sim, {-1, 2}, {3, 2}), doctest::Contains("the pair's start (-1"), lmp::Error);
  CHECK_THROWS_WITH_AS((void)lmp::experiment::spawn_tilts(sim, {1, 2}, {3, 9}), doctest::Contains("the pair's goal (3"), lmp::Error);
}

// Path failures should come from the terrain, not from the controller: the line-tracking rover
// (of the SE(2) setup) succeeds on easy ground, and arrives heading along its line.
TEST_CASE("rover easy ground: along_line succeeds in >= 99.5% of 400 motions on flat ground and slopes up to 10 degrees") {
  lmp::sim::RoverParameters p;
  p.steering = lmp::sim::RoverSteering::along_line;
  int motions = 0, successes = 0;
  std::vector<double> flat_heading_errors;
  for (const double degrees : {0.0, 2.5, 5.0, 7.5, 10.0}) {
    const double slope = std::tan(degrees * M_PI / 180);
    const auto map = map_of([&](double x, double y) { return slope * (0.6 * x + 0.8 * y); });
    lmp::sim::RoverSimulator sim(map, p);
    lmp::Rng rng(11 + std::uint64_t(degrees * 10));
    for (int i = 0; i < (degrees == 0 ? 200 : 50); ++i) {
      const auto s = sim.settle({lmp::uniform(rng, 1.5, 3.5), lmp::uniform(rng, 1.5, 3.5), lmp::uniform(rng, -M_PI, M_PI)});
      const double d = lmp::uniform(rng, 0.15, 0.5), a = lmp::uniform(rng, -M_PI, M_PI);
      const Eigen::Vector2d target = s.position() + d * Eigen::Vector2d(std::cos(s.theta + a), std::sin(s.theta + a));
      const auto o = sim.drive_to(target);
      ++motions, successes += o.success;
      if (degrees == 0 && o.success) {
        flat_heading_errors.push_back(std::abs(lmp::angle_difference(o.end.theta, std::atan2(target.y() - s.y, target.x() - s.x))));
      }
    }
  }
  CAPTURE(motions);
  CHECK(successes >= 398);  // >= 99.5%
  REQUIRE(flat_heading_errors.size() > 100);
  std::nth_element(flat_heading_errors.begin(), flat_heading_errors.begin() + 100, flat_heading_errors.end());
  CHECK(flat_heading_errors[100] < 5 * M_PI / 180);  // the median; towards_target: 15 degrees
}
