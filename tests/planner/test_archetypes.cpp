// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// The concepts ask exactly what the planners use: a space with only a metric, steering,
// sampling and bounds plans (with the brute-force index); a user's own pose type gets heading
// tolerances honoured; what is missing a required member is rejected at compile time.
#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/nearest/kd_tree.hpp>
#include <lmp/nearest/linear.hpp>
#include <lmp/planner/rrt.hpp>
#include <lmp/space/r2.hpp>
#include <lmp/space/se2.hpp>

namespace {
/// The least a ConfigurationSpace can be: the interval [0, 10], no embedding, no interpolation.
struct Line {
  using Scalar = double;
  using State = double;
  static constexpr int dimension = 1;
  [[nodiscard]] double distance(double a, double b) const { return std::abs(a - b); }
  [[nodiscard]] double steer(double from, double to, double length) const {
    return std::abs(to - from) <= length ? to : from + std::copysign(length, to - from);
  }
  [[nodiscard]] double sample(lmp::Rng& rng) const { return lmp::uniform(rng, 0, 10); }
  [[nodiscard]] bool contains(double q) const { return q >= 0 && q <= 10; }
};
/// Motions succeed unless they cross the "river" at 5 +- 0.1 (p = 0.9 then).
struct RiverModel {
  using Features = char;
  [[nodiscard]] Features features(double) const { return 0; }
  [[nodiscard]] lmp::MotionEstimate estimate(Features, double a, double b) const {
    const bool crosses = std::min(a, b) < 5.1 && std::max(a, b) > 4.9;
    return {crosses ? 0.9 : 1.0, std::abs(b - a)};
  }
};

/// A user's own pose type, in float, with a position() and a theta like Pose2.
struct MyPose {
  float x = 0, y = 0, theta = 0;
  [[nodiscard]] Eigen::Vector2f position() const { return {x, y}; }
};
/// Poses on [0, 10]^2 with the Se2Space metric (heading weight 1).
struct MyPoseSpace {
  using Scalar = double;
  using State = MyPose;
  static constexpr int dimension = 3;
  lmp::Se2Space<double> se2{lmp::Box<double, 2>({0, 0}, {10, 10}), 1.0};
  static lmp::Pose2<double> pose(const MyPose& q) { return {q.x, q.y, q.theta}; }
  static MyPose mine(const lmp::Pose2<double>& q) { return {float(q.x), float(q.y), float(q.theta)}; }
  [[nodiscard]] double distance(const MyPose& a, const MyPose& b) const { return se2.distance(pose(a), pose(b)); }
  [[nodiscard]] MyPose steer(const MyPose& a, const MyPose& b, double length) const {
    return mine(se2.steer(pose(a), pose(b), length));
  }
  [[nodiscard]] MyPose sample(lmp::Rng& rng) const { return mine(se2.sample(rng)); }
  [[nodiscard]] bool contains(const MyPose& q) const { return se2.contains(pose(q)); }
};
struct FreeModel {
  using Features = char;
  [[nodiscard]] Features features(const MyPose&) const { return 0; }
  [[nodiscard]] lmp::MotionEstimate estimate(Features, const MyPose&, const MyPose&) const { return {1, 1}; }
};

/// An index without state(i), which Sst needs of its witnesses.
struct NoStateIndex {
  explicit NoStateIndex(Line) {}
  std::size_t add(double) { return 0; }
  [[nodiscard]] std::size_t size() const { return 0; }
  [[nodiscard]] std::size_t nearest(double) const { return 0; }
  void within(double, double, std::vector<std::size_t>&) const {}
};
}  // namespace

static_assert(lmp::ConfigurationSpace<Line>);
static_assert(!lmp::EmbeddedSpace<Line>);
static_assert(!lmp::InterpolatingSpace<Line>);
static_assert(lmp::EmbeddedSpace<lmp::R2Space<double>> && lmp::InterpolatingSpace<lmp::R2Space<double>>);
static_assert(lmp::EmbeddedSpace<lmp::Se2Space<double>> && lmp::InterpolatingSpace<lmp::Se2Space<double>>);
static_assert(lmp::NearestIndex<lmp::LinearIndex<Line>, Line>);
static_assert(!lmp::NearestIndex<NoStateIndex, Line>);
static_assert(lmp::PoseState<MyPose> && lmp::PoseState<lmp::Pose2<double>>);
static_assert(!lmp::PoseState<Eigen::Vector2d>);
static_assert(lmp::LocalMotionModel<RiverModel, Line>);

TEST_CASE("archetypes: a space with no embedding plans with the brute-force index") {
  lmp::Rrt<Line, RiverModel, lmp::SurvivalRisk, lmp::LinearIndex<Line>> planner(
      Line{}, {}, {}, {.range = 1, .tau = 0.5, .budget = {.max_iterations = 10'000, .stop_at_first_solution = true}});
  const auto plan = planner.solve(1.0, {9.0, 0.05});
  REQUIRE(plan.solved);
  CHECK(std::abs(plan.states.back() - 9.0) <= 0.05);
  int crossings = 0;  // edges that touch the river, each p = 0.9
  for (std::size_t i = 0; i + 1 < plan.states.size(); ++i) {
    crossings += std::min(plan.states[i], plan.states[i + 1]) < 5.1 && std::max(plan.states[i], plan.states[i + 1]) > 4.9;
  }
  CHECK(crossings >= 1);
  CHECK(plan.success_probability() == doctest::Approx(std::pow(0.9, crossings)));
}

TEST_CASE("archetypes: a user's pose type gets its goal heading tolerance honoured") {
  const MyPose goal_pose{8, 8, float(std::numbers::pi / 2)};
  lmp::Goal<MyPose> goal{goal_pose, 0.5, 0.2};
  lmp::Rrt<MyPoseSpace, FreeModel, lmp::PathLength, lmp::LinearIndex<MyPoseSpace>> planner(
      MyPoseSpace{}, {}, {}, {.range = 0.5, .goal_bias = 0.2, .budget = {.max_iterations = 20'000, .stop_at_first_solution = true}});
  const auto plan = planner.solve({1, 1, 0}, goal);
  REQUIRE(plan.solved);
  CHECK((plan.states.back().position() - goal_pose.position()).norm() <= 0.5);
  CHECK(std::abs(lmp::angle_difference(double(plan.states.back().theta), double(goal_pose.theta))) <= 0.2);
  CHECK(lmp::reaches(MyPoseSpace{}, goal, plan.states.back()));
  CHECK_FALSE(lmp::reaches(MyPoseSpace{}, goal, MyPose{8, 8, 0}));  // right place, wrong heading
}

TEST_CASE("archetypes: a heading tolerance on states without a heading is an error, not ignored") {
  lmp::Rrt<Line, RiverModel, lmp::PathLength, lmp::LinearIndex<Line>> planner(Line{}, {}, {});
  lmp::Goal<double> goal{9.0, 0.1, 0.3};
  CHECK_THROWS_WITH_AS((void)planner.solve(1.0, goal), doctest::Contains("heading"), lmp::Error);
}
