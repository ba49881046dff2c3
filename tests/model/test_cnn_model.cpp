// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// CnnModel against the network called by hand on a patch cut by an independent oracle (the
// README's formula, the paper's sizes and resolutions), with the motion encoded by hand.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/nn/initialise.hpp>
#include <lmp/terrain/terrain_families.hpp>

#include "fixtures/patch_oracle.hpp"

namespace {
std::shared_ptr<const lmp::Heightmap> terrain() {
  return std::make_shared<const lmp::Heightmap>(
      lmp::generate_terrain({.family = lmp::TerrainFamily::bumps, .size = 6.0, .cells = 300, .max_height = 0.4, .seed = 2}));
}
/// The oracle's patch as the network's float input.
std::vector<float> oracle_input(const lmp::Heightmap& map, Eigen::Vector2d q, double heading, int size, double res,
                                bool subtract_centre) {
  const auto p = lmp::test::oracle_patch(map, q, heading, size, res, subtract_centre);
  return {p.begin(), p.end()};
}
/// Features computed from the oracle's patch differ from the model's by float rounding only.
template <class A, class B>
void check_same_features(const A& model_features, const B& oracle_features) {
  CHECK((model_features - oracle_features).norm() <= 1e-4 * (1 + oracle_features.norm()));
}
template <class Net>
std::shared_ptr<const Net> network(std::uint64_t seed) {
  auto net = std::make_shared<Net>();
  lmp::nn::initialise(*net, seed);
  return net;
}
}  // namespace

static_assert(lmp::LocalMotionModel<lmp::RoverSetup::Model, lmp::RoverSetup::Space>);
static_assert(lmp::BatchedMotionModel<lmp::RoverSetup::Model, Eigen::Vector2d, Eigen::Vector2d>);
static_assert(lmp::RangeLimitedModel<lmp::RoverSetup::Model, Eigen::Vector2d, Eigen::Vector2d>);
static_assert(lmp::BatchedMotionModel<lmp::DiffDriveSetup::Model, lmp::Pose2<double>, lmp::Twist>);

TEST_CASE("rover model: features and heads equal the network on the patch, targets in the robot frame") {
  using Net = lmp::RoverSetup::Net;
  const auto map = terrain();
  const auto net = network<Net>(1);
  const double heading = 0.7;
  const lmp::RoverSetup::Model model(net, map, lmp::RoverSetup::geometry, {.heading = heading});
  const Eigen::Vector2d q(2.5, 3.1);
  const auto patch = oracle_input(*map, q, heading, 100, 0.02, true);  // 100 x 100 at 2 cm, centre subtracted
  typename Net::Workspace ws;
  const auto features = model.features(q);
  check_same_features(features, net->features(patch.data(), ws));
  // 0.3 m straight ahead is (0.3, 0); 0.2 m to the left is (0, 0.2); behind-right (-0.1, -0.25).
  const Eigen::Vector2d ahead(std::cos(heading), std::sin(heading)), left(-std::sin(heading), std::cos(heading));
  for (const auto& offset : std::vector<std::pair<double, double>>{{0.3, 0}, {0, 0.2}, {-0.1, -0.25}}) {
    const double forward = offset.first, leftward = offset.second;  // clang 14: no bindings in CAPTURE
    CAPTURE(forward);
    CAPTURE(leftward);
    const Eigen::Vector2d target = q + forward * ahead + leftward * left;
    const auto expected = net->head(features, typename Net::Motion(float(forward), float(leftward)));
    const auto e = model.estimate(features, q, target);
    CHECK(e.success == doctest::Approx(expected.success).epsilon(1e-6));
    CHECK(e.duration == doctest::Approx(expected.regression).epsilon(1e-5));
  }
}

TEST_CASE("rover model: the 0.15-0.5 m range rule, and batched estimates equal single ones") {
  const lmp::RoverSetup::Model model(network<lmp::RoverSetup::Net>(2), terrain(), lmp::RoverSetup::geometry);
  const Eigen::Vector2d q(3, 3);
  const auto f = model.features(q);
  std::vector<Eigen::Vector2d> targets;
  for (const double d : {0.1, 0.149, 0.15, 0.3, 0.5, 0.501, 0.7}) targets.push_back(q + Eigen::Vector2d(0, d));
  std::vector<lmp::MotionEstimate> batch(targets.size());
  model.estimate(f, q, targets, batch);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const double d = (targets[i] - q).norm();
    CAPTURE(d);
    const bool inside = d >= 0.15 && d <= 0.5;
    CHECK(model.in_range(q, targets[i]) == inside);
    const auto single = model.estimate(f, q, targets[i]);
    if (!inside) CHECK(single.success == 0.0);
    if (inside) CHECK(single.success > 0.0);
    CHECK(batch[i].success == doctest::Approx(single.success).epsilon(1e-6));
    CHECK(batch[i].duration == doctest::Approx(single.duration).epsilon(1e-5));
  }
}

TEST_CASE("diffdrive model: raw-height patch at the pose, controls as (v, omega) times the weights' motion scale") {
  using Net = lmp::DiffDriveSetup::Net;
  const auto map = terrain();
  const auto net = network<Net>(3);
  const lmp::DiffDriveSetup::Model model(net, map, lmp::DiffDriveSetup::geometry);
  const lmp::Pose2<double> q{1.2, 4.0, -2.0};
  const auto patch = oracle_input(*map, q.position(), q.theta, 80, 0.00625, false);  // 80 x 80 at 0.625 cm, raw
  typename Net::Workspace ws;
  const auto f = model.features(q);
  check_same_features(f, net->features(patch.data(), ws));
  // The published convention (scale 1): the head sees v in m/s and omega in rad/s.
  const auto head_sees = [&](const Net& n, float v, float omega) {
    typename Net::Workspace w;
    return n.evaluate(patch.data(), typename Net::Motion(v, omega), w).success;
  };
  auto unscaled = std::make_shared<Net>(*net);
  unscaled->set_motion_scale(Net::Motion::Ones());
  const lmp::DiffDriveSetup::Model published(unscaled, map, lmp::DiffDriveSetup::geometry);
  // lmp's training convention (scale 12.5, 1): the same head sees v / 0.08.
  auto scaled = std::make_shared<Net>(*net);
  scaled->set_motion_scale(Net::Motion(12.5f, 1.0f));
  const lmp::DiffDriveSetup::Model trained(scaled, map, lmp::DiffDriveSetup::geometry);
  for (const lmp::Twist u : {lmp::Twist{0.08, 0.3}, lmp::Twist{-0.08, -0.5}}) {
    CHECK(published.estimate(f, q, u).success == doctest::Approx(head_sees(*unscaled, float(u.v), float(u.omega))).epsilon(1e-4));
    CHECK(trained.estimate(f, q, u).success ==
          doctest::Approx(head_sees(*unscaled, float(u.v / 0.08), float(u.omega))).epsilon(1e-4));
  }
  CHECK_FALSE(model.in_range(q, {0.08, 0.6}));
  CHECK(model.estimate(f, q, {0.2, 0}).success == 0.0);
}

TEST_CASE("threads: copies of a CnnModel give the same estimates as one copy in turn") {
  const lmp::RoverSetup::Model model(network<lmp::RoverSetup::Net>(4), terrain(), lmp::RoverSetup::geometry);
  std::vector<Eigen::Vector2d> starts;
  for (int i = 0; i < 8; ++i) starts.push_back(Eigen::Vector2d(1 + 0.5 * i, 2 + 0.3 * i));
  std::vector<double> serial, parallel(starts.size() * 2);
  for (const auto& q : starts) serial.push_back(model.estimate(model.features(q), q, q + Eigen::Vector2d(0.3, 0)).success);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t, copy = model] {
      for (std::size_t i = 0; i < starts.size(); ++i) {
        const auto& q = starts[i];
        parallel[std::size_t(t) * starts.size() + i] = copy.estimate(copy.features(q), q, q + Eigen::Vector2d(0.3, 0)).success;
      }
    });
  }
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < starts.size(); ++i) {
    CHECK(parallel[i] == serial[i]);
    CHECK(parallel[starts.size() + i] == serial[i]);
  }
  CHECK_THROWS_AS(lmp::RoverSetup::Model(nullptr, terrain(), lmp::RoverSetup::geometry), lmp::Error);
}
