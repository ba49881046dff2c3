// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <memory>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <lmp/nn/weights.hpp>
#include <lmp/ompl/bridge.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/terrain/heightmap_io.hpp>
#include <lmp/terrain/terrain_families.hpp>

#ifndef LMP_SOURCE_DIR
#error "LMP_SOURCE_DIR: the models and maps"
#endif

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace oc = ompl::control;

namespace {

// Goals on SE(2) by position only, within `radius` (lmp's goals on poses ignore the heading too).
class PositionGoal : public ob::GoalRegion {
 public:
  PositionGoal(const ob::SpaceInformationPtr& si, Eigen::Vector2d goal, double radius)
      : ob::GoalRegion(si), goal_(std::move(goal)) {
    setThreshold(radius);
  }
  double distanceGoal(const ob::State* s) const override { return (lmp::ompl::to_pose2(s).position() - goal_).norm(); }

 private:
  Eigen::Vector2d goal_;
};

ob::PlannerTerminationCondition solved_or_after(const ob::ProblemDefinitionPtr& pdef, double seconds) {
  return ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(seconds),
                                           ob::exactSolnPlannerTerminationCondition(pdef));
}

}  // namespace

TEST_CASE_TEMPLATE("ompl: geometric planners plan with the rover's network; lmp re-estimates every edge above tau",
                   Planner, og::RRTstar, og::RRTConnect, og::PRMstar) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  using Setup = lmp::RoverSetup;
  auto net = std::make_shared<Setup::Net>();
  lmp::nn::load_weights(*net, LMP_SOURCE_DIR "/models/rover.safetensors");
  auto map = std::make_shared<const lmp::Heightmap>(
      lmp::generate_terrain({.family = lmp::TerrainFamily::bumps, .size = 4, .cells = 200, .max_height = 0.1, .seed = 3}));
  const Setup::Model model(net, map, Setup::geometry, {.heading = 0.0});

  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.7, 3.3);  // the rover's map margin
  auto si = std::make_shared<ob::SpaceInformation>(space);
  using Estimator = lmp::ompl::MotionEstimator<Setup::Model>;
  auto estimator = std::make_shared<Estimator>(model, &lmp::ompl::to_vector2);
  si->setStateValidityChecker([](const ob::State*) { return true; });
  si->setMotionValidator(std::make_shared<lmp::ompl::MotionValidator<Estimator>>(si, estimator, Setup::tau));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  start[0] = 1.0, start[1] = 1.0, goal[0] = 2.8, goal[1] = 2.6;
  pdef->setStartAndGoalStates(start, goal, Setup::goal_tolerance);  // RRTConnect and PRM* sample the goal
  auto objective = std::make_shared<lmp::ompl::Objective<Estimator>>(si, estimator);
  objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));  // any path will do: stop at the first
  pdef->setOptimizationObjective(objective);
  auto planner = std::make_shared<Planner>(si);
  if constexpr (requires { planner->setRange(0.45); }) planner->setRange(Setup::range);
  planner->setProblemDefinition(pdef);
  planner->setup();
  REQUIRE(planner->solve(solved_or_after(pdef, 30)) == ob::PlannerStatus::EXACT_SOLUTION);
  const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  REQUIRE(path->getStateCount() >= 2);
  double risk = 0;
  for (std::size_t i = 0; i + 1 < path->getStateCount(); ++i) {  // lmp, not the cache, on every edge
    const Eigen::Vector2d a = lmp::ompl::to_vector2(path->getState(i)), b = lmp::ompl::to_vector2(path->getState(i + 1));
    CAPTURE(i);
    REQUIRE(model.in_range(a, b));
    const double p = model.estimate(model.features(a), a, b).success;
    CHECK(p > Setup::tau);
    risk += -std::log(p);
  }
  // The objective's path cost is the survival risk of the same edges.
  CHECK(path->cost(pdef->getOptimizationObjective()).value() == doctest::Approx(risk).epsilon(1e-9));
  CHECK(estimator->model_calls() > 0);
}

TEST_CASE("ompl: one model call serves both the validity check and the cost of a motion") {
  using Setup = lmp::RoverSetup;
  auto net = std::make_shared<Setup::Net>();
  lmp::nn::load_weights(*net, LMP_SOURCE_DIR "/models/rover.safetensors");
  auto map = std::make_shared<const lmp::Heightmap>(
      lmp::generate_terrain({.family = lmp::TerrainFamily::bumps, .size = 4, .cells = 200, .max_height = 0.1, .seed = 3}));
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.7, 3.3);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  using Estimator = lmp::ompl::MotionEstimator<Setup::Model>;
  auto estimator = std::make_shared<Estimator>(Setup::Model(net, map, Setup::geometry, {.heading = 0.0}), &lmp::ompl::to_vector2);
  const lmp::ompl::MotionValidator<Estimator> validator(si, estimator, Setup::tau);
  const lmp::ompl::Objective<Estimator> objective(si, estimator);
  ob::ScopedState<> a(space), b(space);
  a[0] = 1.0, a[1] = 1.0, b[0] = 1.3, b[1] = 1.1;
  const bool valid = validator.checkMotion(a.get(), b.get());
  const double cost = objective.motionCost(a.get(), b.get()).value();
  CHECK(estimator->model_calls() == 1);
  const double p = estimator->model().estimate(estimator->model().features({1.0, 1.0}), {1.0, 1.0}, {1.3, 1.1}).success;
  CHECK(valid == (p > Setup::tau));
  CHECK(cost == doctest::Approx(-std::log(p)));
  CHECK_FALSE(objective.isSymmetric());
  (void)objective.motionCost(b.get(), a.get());  // the other direction is another motion
  CHECK(estimator->model_calls() == 2);
}

TEST_CASE("ompl: control SST plans with the diffdrive's network; lmp re-estimates every control above tau") {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  using Setup = lmp::DiffDriveSetup;
  auto net = std::make_shared<Setup::Net>();
  lmp::nn::load_weights(*net, LMP_SOURCE_DIR "/models/diffdrive.safetensors");
  auto map = std::make_shared<const lmp::Heightmap>(
      lmp::read_heightmap(LMP_SOURCE_DIR "/maps/door.png", {.resolution = 0.00625, .height_scale = 0.2}));
  const Setup::Model model(net, map, Setup::geometry);

  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0), bounds.setHigh(5);
  space->setBounds(bounds);
  auto controls = std::make_shared<oc::RealVectorControlSpace>(space, 2);
  ob::RealVectorBounds limits(2);
  limits.setLow(0, -0.08), limits.setHigh(0, 0.08), limits.setLow(1, -0.5), limits.setHigh(1, 0.5);
  controls->setBounds(limits);
  auto si = std::make_shared<oc::SpaceInformation>(space, controls);
  auto propagator = std::make_shared<lmp::ompl::UnicyclePropagator<Setup::Model>>(si, model, Setup::tau);
  si->setStatePropagator(propagator);
  si->setStateValidityChecker([&](const ob::State* s) { return propagator->valid_end(*si, s); });
  si->setPropagationStepSize(1.0);
  si->setMinMaxControlDuration(1, 1);
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::SE2StateSpace> start(space);
  start->setXY(1.5, 4.0), start->setYaw(0);
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<PositionGoal>(si, Eigen::Vector2d(2.5, 4.2), 0.1));
  auto length = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  length->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));  // stop at the first path
  pdef->setOptimizationObjective(length);
  auto planner = std::make_shared<oc::SST>(si);
  planner->setSelectionRadius(0.2);
  planner->setPruningRadius(0.1);
  planner->setProblemDefinition(pdef);
  planner->setup();
  REQUIRE(planner->solve(solved_or_after(pdef, 60)) == ob::PlannerStatus::EXACT_SOLUTION);
  const auto* path = pdef->getSolutionPath()->as<oc::PathControl>();
  REQUIRE(path->getControlCount() >= 1);
  for (std::size_t i = 0; i < path->getControlCount(); ++i) {
    const lmp::Pose2<double> q = lmp::ompl::to_pose2(path->getState(i));
    const double* u = path->getControl(i)->as<oc::RealVectorControlSpace::ControlType>()->values;
    const lmp::Twist twist{u[0] < 0 ? -0.08 : 0.08, u[1]};
    CAPTURE(i);
    CHECK(model.estimate(model.features(q), q, twist).success > Setup::tau);
    const lmp::Pose2<double> end = lmp::unicycle_arc(q, twist, 1.0), next = lmp::ompl::to_pose2(path->getState(i + 1));
    CHECK(std::hypot(end.x - next.x, end.y - next.y) < 1e-9);
  }
  CHECK(propagator->model_calls() > 0);
}
