// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include <lmp/sim/diffdrive.hpp>
#include <lmp/terrain/obstacle_maps.hpp>

namespace {
using lmp::Pose2;
using lmp::Twist;

// A flat 5 m map at 0.625 cm with boxes [x0, x1] x [y0, y1] of the given heights.
struct Box {
  double x0, x1, y0, y1, z;
};
lmp::Heightmap flat_with(std::initializer_list<Box> boxes) {
  const double res = 0.00625;
  lmp::HeightArray h = lmp::HeightArray::Zero(800, 800);
  for (const Box& b : boxes) {
    for (int r = 0; r < 800; ++r) {
      for (int c = 0; c < 800; ++c) {
        const double x = (c + 0.5) * res, y = (r + 0.5) * res;
        if (x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1) h(r, c) = float(b.z);
      }
    }
  }
  return lmp::Heightmap(std::move(h), res);
}

// An independent oracle: every point of every part on a 2 mm grid, at 1 kHz.
bool brute_force_success(const lmp::Heightmap& map, const lmp::sim::DiffDriveBody& body, const Pose2<double>& q,
                         const Twist& u) {
  for (int k = 0; k <= 1000; ++k) {
    const auto p = lmp::unicycle_arc(q, u, k / 1000.0);
    for (const auto& part : body.parts) {
      for (double a = part.x0; a <= part.x1 + 1e-9; a += 0.002) {
        for (double b = part.y0; b <= part.y1 + 1e-9; b += 0.002) {
          const double x = p.x + std::cos(p.theta) * a - std::sin(p.theta) * b;
          const double y = p.y + std::sin(p.theta) * a + std::cos(p.theta) * b;
          if (!map.contains(x, y)) return false;
          const auto c = Eigen::Index(x / map.resolution()), r = Eigen::Index(y / map.resolution());
          if (map.heights()(r, c) > part.bottom) return false;
        }
      }
    }
  }
  return true;
}
}  // namespace

TEST_CASE("diffdrive sim: driving at a wall stops at the analytic contact time") {
  const auto map = flat_with({{1.0, 5.0, 0, 5, 0.1}});
  const lmp::sim::DiffDriveSimulator sim(map);
  // The body's front is 5.5 cm ahead of its centre: 4 cm to go at 8 cm/s is 0.5 s.
  const Pose2<double> q{1.0 - 0.055 - 0.04, 2.5, 0};
  REQUIRE_FALSE(sim.collides(q));
  const auto o = sim.simulate(q, {0.08, 0}, 1.0);
  CHECK_FALSE(o.success);
  CHECK(o.contact_time == doctest::Approx(0.5).epsilon(0.025));
  CHECK(o.distance == doctest::Approx(0.04).epsilon(0.03));
  CHECK_FALSE(sim.collides(o.end));
  // Backing away succeeds and travels the full 8 cm.
  const auto back = sim.simulate(o.end, {-0.08, 0.3}, 1.0);
  CHECK(back.success);
  CHECK(back.distance == doctest::Approx(0.08));
}

TEST_CASE("diffdrive execution: a plan's controls run until the first contact, where the wall is") {
  const auto map = flat_with({{1.0, 5.0, 0, 5, 0.1}});
  const lmp::sim::DiffDriveSimulator sim(map);
  // Straight at 8 cm/s from 30.5 cm before the front touches: three motions of 8 cm succeed,
  // the fourth touches after 0.8125 s, and the fifth never runs.
  const Pose2<double> q{1.0 - 0.055 - 0.305, 2.5, 0};
  const std::vector<Twist> controls(5, Twist{0.08, 0});
  const auto run = lmp::sim::execute_controls(sim, q, controls, 1.0);
  CHECK(run.planned == 5);
  REQUIRE(run.segments.size() == 4);
  for (int k = 0; k < 3; ++k) {
    CHECK(run.segments[std::size_t(k)].success);
    CHECK(run.segments[std::size_t(k)].end.x == doctest::Approx(q.x + 0.08 * (k + 1)));
  }
  CHECK_FALSE(run.segments[3].success);
  CHECK(run.segments[3].failure == int(lmp::sim::Failure::contact));
  CHECK(run.segments[3].duration == doctest::Approx(0.8125).epsilon(0.02));
  CHECK_FALSE(run.success());
  CHECK(run.duration() == doctest::Approx(3.8125).epsilon(0.01));
  // Backing away all the way succeeds; a start inside the wall fails its first motion at once.
  CHECK(lmp::sim::execute_controls(sim, q, std::vector<Twist>(3, Twist{-0.08, 0}), 1.0).success());
  const auto inside = lmp::sim::execute_controls(sim, {1.2, 2.5, 0}, controls, 1.0);
  REQUIRE(inside.segments.size() == 1);
  CHECK(inside.segments[0].duration == 0);
}

TEST_CASE("diffdrive sim: the arm on the right passes over low obstacles, not over tall ones") {
  const Pose2<double> q{2.0, 2.5, 0};  // facing +x; the arm spans y in [2.345, 2.445] (right)
  const auto under_arm = [](double z) { return Box{2.05, 2.2, 2.36, 2.43, z}; };
  CHECK(lmp::sim::DiffDriveSimulator(flat_with({under_arm(0.02)})).simulate(q, {0.08, 0}, 1.0).success);
  CHECK_FALSE(lmp::sim::DiffDriveSimulator(flat_with({under_arm(0.06)})).simulate(q, {0.08, 0}, 1.0).success);
  // The same tall box on the left, where there is no arm, is never touched.
  CHECK(lmp::sim::DiffDriveSimulator(flat_with({{2.05, 2.2, 2.57, 2.64, 0.06}})).simulate(q, {0.08, 0}, 1.0).success);
  // A 2 cm box in front of the body (5 mm clearance) stops it.
  CHECK_FALSE(lmp::sim::DiffDriveSimulator(flat_with({{2.1, 2.2, 2.45, 2.55, 0.02}})).simulate(q, {0.08, 0}, 1.0).success);
  // Leaving the map is a contact.
  CHECK(lmp::sim::DiffDriveSimulator(flat_with({})).collides({0.01, 2.5, 0}));
}

TEST_CASE("diffdrive sim: labels agree with a dense brute-force check on random obstacle maps") {
  const auto map = lmp::random_obstacle_map({.seed = 3});
  const lmp::sim::DiffDriveBody body;
  const lmp::sim::DiffDriveSimulator sim(map, body);
  lmp::Rng rng(4);
  const lmp::UnicycleSystem system(lmp::Se2Space<double>(lmp::Box<double, 2>({0, 0}, {5, 5})));
  int agree = 0, failures = 0;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    // Starts near obstacles make the check interesting: keep drawing until one is close.
    Pose2<double> q;
    do {
      q = lmp::sim::random_free_pose(sim, rng);
    } while (sim.simulate(q, {0.08, 0}, 3.0).success && sim.simulate(q, {-0.08, 0}, 3.0).success && lmp::uniform01(rng) < 0.8);
    const Twist u = system.sample_control(rng);
    const bool label = sim.simulate(q, u, 1.0).success;
    agree += label == brute_force_success(map, body, q, u);
    failures += !label;
  }
  MESSAGE(agree << " of " << n << " labels agree; " << failures << " failures");
  CHECK(agree >= int(0.99 * n));
  CHECK(failures > n / 10);
}

TEST_CASE("diffdrive collection: 1 s segments of admissible controls, reversing on contact, deterministic") {
  const auto map = lmp::random_obstacle_map({.seed = 5});
  const lmp::sim::DiffDriveSimulator sim(map);
  lmp::Rng a(9), b(9);
  const auto log = lmp::sim::collect_segments(sim, {.segments = 2000}, a);
  REQUIRE(log.size() == 2000);
  CHECK(lmp::sim::collect_segments(sim, {.segments = 2000}, b).back().start == log.back().start);
  const lmp::UnicycleSystem system(lmp::Se2Space<double>(lmp::Box<double, 2>({0, 0}, {5, 5})));
  int failures = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const auto& s = log[i];
    CHECK(system.admissible(s.control));
    // Each label is what the simulator says for that segment alone.
    const auto again = sim.simulate(s.start, s.control, 1.0);
    CHECK(again.success == s.success);
    CHECK(again.distance == s.distance);
    failures += !s.success;
    if (!s.success && i + 1 < log.size() && log[i + 1].start == again.end) CHECK(log[i + 1].control.v == -s.control.v);
  }
  MESSAGE(failures << " contacts in " << log.size() << " segments");
  CHECK(failures > 20);
  CHECK(failures < 1000);
}

TEST_CASE("obstacle maps: deterministic, walled, with obstacles below and above the arm") {
  const auto a = lmp::random_obstacle_map({.seed = 1}), b = lmp::random_obstacle_map({.seed = 1});
  CHECK(a.heights().isApprox(b.heights()));
  CHECK_FALSE(a.heights().isApprox(lmp::random_obstacle_map({.seed = 2}).heights()));
  CHECK(a.rows() == 800);
  CHECK(a.heights()(0, 400) > 0.1f);  // border wall
  const auto& h = a.heights();
  CHECK(((h > 0.005f) && (h < 0.04f)).count() > 1000);  // low obstacles exist
  CHECK((h > 0.05f).count() > 1000);
  CHECK((h == 0.0f).count() > h.size() / 2);  // mostly free floor
  CHECK_THROWS_AS((void)lmp::random_obstacle_map({.resolution = 0}), lmp::Error);
}
