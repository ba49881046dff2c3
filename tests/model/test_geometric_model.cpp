// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <cmath>
#include <memory>

#include <lmp/model/geometric_model.hpp>
#include <lmp/random.hpp>
#include <lmp/space/r2.hpp>

namespace {
// A 4 m map at 2 cm whose height is f(x, y) at the cell centres.
template <class F>
lmp::Heightmap map_of(F f) {
  lmp::HeightArray h(200, 200);
  for (int r = 0; r < 200; ++r) {
    for (int c = 0; c < 200; ++c) h(r, c) = float(f((c + 0.5) * 0.02, (r + 0.5) * 0.02));
  }
  return lmp::Heightmap(std::move(h), 0.02);
}
}  // namespace

TEST_CASE("traversability: a plane's slope exactly, no roughness, steps of one cell's rise") {
  const auto plane = map_of([](double x, double y) { return 0.2 * x + 0.1 * y; });
  const lmp::TraversabilityMaps maps(plane, 0.3);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(2, 2), Eigen::Vector2d(0.05, 3.9)}) {  // inside, and at the border
    const auto [slope, roughness, step] = maps.at(p);
    CHECK(slope == doctest::Approx(std::atan(std::hypot(0.2, 0.1))).epsilon(1e-4));
    CHECK(roughness == doctest::Approx(0).scale(1e-3));
    CHECK(step == doctest::Approx(0.2 * 0.02).epsilon(1e-3));  // the steeper neighbour
  }
}

TEST_CASE("traversability: a 10 cm step is seen within the footprint radius of it, not beyond") {
  const auto step_map = map_of([](double x, double) { return x > 2.0 ? 0.1 : 0.0; });
  const lmp::TraversabilityMaps maps(step_map, 0.3);
  CHECK(maps.at({1.8, 2})[2] == doctest::Approx(0.1));
  CHECK(maps.at({2.25, 2})[2] == doctest::Approx(0.1));
  CHECK(maps.at({1.6, 2})[2] == 0.0);
  CHECK(maps.at({2.0, 2})[1] > 0.02);  // rough where the plane fits a step
  // Along a motion: the worst of the segment, whether or not its ends see the step.
  const auto f = lmp::geometric_features(maps, {1.5, 2, 0}, {2.6, 2});
  CHECK(f[2] == doctest::Approx(0.1));
  CHECK(f[3] == doctest::Approx(1.1));
  CHECK(f[4] == doctest::Approx(0));
  CHECK(lmp::geometric_features(maps, {1.5, 2, 0}, {1.5, 1.5})[4] == doctest::Approx(M_PI / 2));
  CHECK_THROWS_AS(lmp::TraversabilityMaps(step_map, 0.001), lmp::Error);
}

TEST_CASE("geometric fit: logistic regression recovers the weights that made the labels") {
  lmp::Rng rng(4);
  const std::array<double, 6> truth{2.0, -3.0, -20.0, -10.0, 1.0, -0.5};
  std::vector<std::array<double, 5>> features;
  std::vector<bool> success;
  std::vector<double> duration;
  for (int i = 0; i < 20000; ++i) {
    const std::array<double, 5> f{lmp::uniform(rng, 0, 0.5), lmp::uniform(rng, 0, 0.1), lmp::uniform(rng, 0, 0.3),
                                  lmp::uniform(rng, 0.15, 0.5), lmp::uniform(rng, 0, 3.1)};
    double z = truth[0];
    for (std::size_t k = 0; k < 5; ++k) z += truth[k + 1] * f[k];
    features.push_back(f);
    success.push_back(lmp::uniform01(rng) < 1 / (1 + std::exp(-z)));
    duration.push_back(0.5 + 4 * f[3] + 0.8 * f[4]);
  }
  lmp::GeometricParameters p;
  lmp::fit_geometric(features, success, duration, p);
  for (std::size_t k = 0; k < 6; ++k) {
    CAPTURE(k);
    CHECK(p.success[k] == doctest::Approx(truth[k]).epsilon(0.15));
  }
  CHECK(p.duration[0] == doctest::Approx(0.5));
  CHECK(p.duration[1] == doctest::Approx(4.0));
  CHECK(p.duration[2] == doctest::Approx(0.8));
  const std::vector<bool> all_true(features.size(), true);
  CHECK_THROWS_AS(lmp::fit_geometric(features, all_true, duration, p), lmp::Error);
}

TEST_CASE("geometric model: a LocalMotionModel over positions with the rover's range rule") {
  static_assert(lmp::LocalMotionModel<lmp::GeometricModel, lmp::R2Space<double>>);
  auto maps = std::make_shared<const lmp::TraversabilityMaps>(map_of([](double x, double) { return x > 2.0 ? 0.1 : 0.0; }), 0.3);
  lmp::GeometricParameters p;
  p.success = {3, 0, 0, -40, 0, 0};
  p.duration = {1, 2, 0};
  const lmp::GeometricModel model(maps, p, 0.0);
  const Eigen::Vector2d a(1.0, 2.0);
  const auto flat = model.estimate(model.features(a), a, {1.4, 2.0});
  CHECK(flat.success == doctest::Approx(1 / (1 + std::exp(-3.0))));
  CHECK(flat.duration == doctest::Approx(1 + 2 * 0.4));
  const Eigen::Vector2d b(1.8, 2.0);
  CHECK(model.estimate(model.features(b), b, {2.2, 2.0}).success == doctest::Approx(1 / (1 + std::exp(-3.0 + 4))));
  CHECK(model.estimate(model.features(a), a, {1.05, 2.0}).success == 0.0);  // shorter than 0.15 m
}
