// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <memory>
#include <utility>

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
    CHECK(roughness < 1e-7);  // rounding noise: the float heights are not exactly a plane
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

// The traversability maps by brute force over every cell of the disc: the reference of the
// span sums that TraversabilityMaps computes.
namespace {
std::array<lmp::HeightArray, 3> brute_force_maps(const lmp::HeightArray& h, double res, int k) {
  const Eigen::Index rows = h.rows(), cols = h.cols();
  std::array<lmp::HeightArray, 3> out{lmp::HeightArray(rows, cols), lmp::HeightArray(rows, cols), lmp::HeightArray(rows, cols)};
  const auto at = [&](Eigen::Index r, Eigen::Index c) { return r < 0 || c < 0 || r >= rows || c >= cols ? NAN : h(r, c); };
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < cols; ++c) {
      Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
      Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
      double sum_z2 = 0, step = 0;
      for (int dy = -k; dy <= k; ++dy) {
        for (int dx = -k; dx <= k; ++dx) {
          const float z = at(r + dy, c + dx);
          if (dx * dx + dy * dy > k * k || std::isnan(z)) continue;
          const Eigen::Vector3d a(1, dx * res, dy * res);
          normal += a * a.transpose(), rhs += a * double(z), sum_z2 += double(z) * z;
          for (const auto& [nr, nc] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
            const float n = at(r + dy + nr, c + dx + nc);
            if (!std::isnan(n)) step = std::max(step, double(std::abs(n - z)));
          }
        }
      }
      const Eigen::Vector3d plane = normal.ldlt().solve(rhs);
      out[0](r, c) = float(std::atan(std::hypot(plane[1], plane[2])));
      out[1](r, c) = float(std::sqrt(std::max(0.0, sum_z2 - plane.dot(rhs)) / normal(0, 0)));
      out[2](r, c) = float(step);
    }
  }
  return out;
}
}  // namespace

TEST_CASE("traversability: every cell as the brute force over the disc gives it, borders included") {
  lmp::Rng rng(7);
  // Rough ground on a slope with a cliff, not square (rows and columns must not swap), and maps
  // narrower than the disc, down to one row or column; disc radii of 15, 3 and 1 cells.
  for (const auto& [rows, cols] : {std::pair{47, 61}, {5, 3}, {1, 9}, {9, 1}}) {
    lmp::HeightArray h(rows, cols);
    for (Eigen::Index r = 0; r < h.rows(); ++r) {
      for (Eigen::Index c = 0; c < h.cols(); ++c) {
        h(r, c) = float(0.4 + 0.01 * double(c) - 0.004 * double(r) + 0.02 * lmp::uniform01(rng) + (c > 30 ? 0.15 : 0.0));
      }
    }
    for (const double res : {0.02, 0.1, 0.3}) {
      const int k = int(std::round(0.3 / res));
      const lmp::TraversabilityMaps maps(lmp::Heightmap(h, res), 0.3);
      const auto want = brute_force_maps(h, res, k);
      float worst[3] = {0, 0, 0};
      for (Eigen::Index r = 0; r < h.rows(); ++r) {
        for (Eigen::Index c = 0; c < h.cols(); ++c) {
          const auto got = maps.at({(double(c) + 0.5) * res, (double(r) + 0.5) * res});
          for (int i = 0; i < 3; ++i) worst[i] = std::max(worst[i], std::abs(float(got[std::size_t(i)]) - want[std::size_t(i)](r, c)));
        }
      }
      INFO(h.rows(), " x ", h.cols(), " cells, radius ", k);
      CHECK(worst[0] < 1e-6);  // slope, rad
      CHECK(worst[1] < 1e-6);  // roughness, m
      CHECK(worst[2] == 0);    // step: the same maximum
    }
  }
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
