// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// The laws every ConfigurationSpace must obey, run over every space on random states.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include <lmp/concepts.hpp>
#include <lmp/space/r2.hpp>
#include <lmp/space/se2.hpp>

namespace {

// Archetypes that must not satisfy the concept.
struct MissingDistance {
  using Scalar = double;
  using State = Eigen::Vector2d;
  static constexpr int dimension = 2;
  State steer(const State& a, const State&, double) const { return a; }
  State sample(lmp::Rng&) const { return {}; }
  bool contains(const State&) const { return true; }
};
struct WrongEmbeddingSize : lmp::R2Space<double> {
  Eigen::Vector3d embed(const State&) const { return {}; }
};

static_assert(lmp::ConfigurationSpace<lmp::R2Space<double>>);
static_assert(lmp::ConfigurationSpace<lmp::R2Space<float>>);
static_assert(lmp::ConfigurationSpace<lmp::Se2Space<double>>);
static_assert(!lmp::ConfigurationSpace<MissingDistance>);
static_assert(lmp::ConfigurationSpace<WrongEmbeddingSize> && !lmp::EmbeddedSpace<WrongEmbeddingSize>);

template <class Space>
Space make_space();
template <>
lmp::R2Space<double> make_space() {
  return lmp::R2Space<double>(lmp::Box<double, 2>({-1, 2}, {3, 5}));
}
template <>
lmp::Se2Space<double> make_space() {
  return lmp::Se2Space<double>(lmp::Box<double, 2>({-1, 2}, {3, 5}), 0.4);
}

bool in_bounds(const lmp::R2Space<double>& s, const Eigen::Vector2d& q) { return s.bounds().contains(q); }
bool in_bounds(const lmp::Se2Space<double>& s, const lmp::Pose2<double>& q) {
  return s.bounds().contains(q.position()) && q.theta >= -std::numbers::pi && q.theta < std::numbers::pi;
}

constexpr double eps = 1e-9;

}  // namespace

TEST_CASE_TEMPLATE("space laws: metric, interpolation, steering, sampling, embedding", Space,
                   lmp::R2Space<double>, lmp::Se2Space<double>) {
  const Space space = make_space<Space>();
  const std::uint64_t seed = 12345;
  CAPTURE(seed);
  lmp::Rng rng(seed);
  for (int trial = 0; trial < 2000; ++trial) {
    CAPTURE(trial);
    const auto a = space.sample(rng), b = space.sample(rng), c = space.sample(rng);
    REQUIRE(in_bounds(space, a));
    const double dab = space.distance(a, b);
    CHECK(space.distance(a, a) == 0.0);
    CHECK(dab >= 0);
    CHECK(dab == doctest::Approx(space.distance(b, a)));
    CHECK(space.distance(a, c) <= dab + space.distance(b, c) + eps);

    // Interpolation: end points, and distance grows linearly along the way.
    CHECK(space.distance(space.interpolate(a, b, 0.0), a) <= eps);
    CHECK(space.distance(space.interpolate(a, b, 1.0), b) <= eps);
    const double t = lmp::uniform01(rng);
    const auto m = space.interpolate(a, b, t);
    CHECK(space.distance(a, m) == doctest::Approx(t * dab).epsilon(1e-9));
    CHECK(space.distance(a, m) + space.distance(m, b) == doctest::Approx(dab).epsilon(1e-9));

    // Steering: never longer than asked, exactly that long when the target is farther, on the way.
    const double length = lmp::uniform(rng, 0.0, 2.0);
    const auto s = space.steer(a, b, length);
    CHECK(space.distance(a, s) <= length + eps);
    if (dab > length) {
      CHECK(space.distance(a, s) == doctest::Approx(length).epsilon(1e-9));
      CHECK(space.distance(a, s) + space.distance(s, b) == doctest::Approx(dab).epsilon(1e-9));
    } else {
      CHECK(space.distance(s, b) <= eps);
    }

    // Embedding: its distance is a lower bound (kd-tree radius queries return a superset).
    CHECK((space.embed(a) - space.embed(b)).norm() <= dab + eps);
  }
}

TEST_CASE("se2: angles wrap, the shortest rotation is taken, heading weight scales") {
  const lmp::Se2Space<double> space(lmp::Box<double, 2>({0, 0}, {1, 1}), 0.5);
  const double pi = std::numbers::pi;
  const lmp::Pose2<double> a{0.5, 0.5, pi - 0.1}, b{0.5, 0.5, -pi + 0.1};
  // Across the +-pi seam the rotation is 0.2 rad, not 2 pi - 0.2.
  CHECK(space.distance(a, b) == doctest::Approx(0.5 * 0.2));
  const auto mid = space.interpolate(a, b, 0.5);
  CHECK(std::abs(std::abs(mid.theta) - pi) < 1e-12);
  CHECK(mid.theta < pi);  // wrapped into [-pi, pi)
  // Position and heading add in quadrature.
  const lmp::Pose2<double> c{0.8, 0.9, pi - 0.1};
  CHECK(space.distance(a, c) == doctest::Approx(0.5));
  const lmp::Pose2<double> d{0.8, 0.9, pi - 0.1 + 0.6};
  CHECK(space.distance(a, d) == doctest::Approx(std::sqrt(0.25 + 0.09)));
  // A pure rotation: the embedding measures the chord 2 w sin(dtheta / 2).
  const lmp::Pose2<double> e{0.5, 0.5, a.theta + 1.0};
  CHECK((space.embed(a) - space.embed(e)).norm() == doctest::Approx(2 * 0.5 * std::sin(0.5)));
}

TEST_CASE("r2: steering along the segment") {
  const lmp::R2Space<double> space(lmp::Box<double, 2>({0, 0}, {10, 10}));
  const Eigen::Vector2d s = space.steer({1, 1}, {4, 5}, 2.5);  // the segment is 5 long
  CHECK(s.x() == doctest::Approx(2.5));
  CHECK(s.y() == doctest::Approx(3.0));
  CHECK(space.contains({10, 10}));
  CHECK_FALSE(space.contains({10.001, 5}));
}

TEST_CASE("bounds and weights are checked") {
  using Box = lmp::Box<double, 2>;
  CHECK_THROWS_AS(Box({0, 0}, {0, 1}), lmp::Error);
  CHECK_THROWS_AS(Box({0, NAN}, {1, 1}), lmp::Error);
  CHECK_THROWS_WITH_AS(Box({0, 2}, {1, 1}), doctest::Contains("axis 1"), lmp::Error);
  const Box box({0, 0}, {1, 1});
  CHECK_THROWS_AS(lmp::Se2Space<double>(box, 0.0), lmp::Error);
  CHECK_THROWS_AS(lmp::Se2Space<double>(box, INFINITY), lmp::Error);
}
