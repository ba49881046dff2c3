// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// lmp's planners side by side with OMPL 1.5's (when found) on the same problem, model and cost:
// the plane [0, 10]^2 with a risk field and a disc obstacle, survival risk, tau = 0.5, range
// 0.45 m. Models: the analytic field itself (cheap), and the same field behind a fixed busy
// cost of 1 us or 100 us per full call (emulating a CNN: lmp pays it once per node through
// features(), OMPL once per motion check and once per motion cost). Every run gets the same
// CPU-time budget; counters are rates per CPU-second of the planning thread.
//
// Counters: iters/s, calls/iter (full model calls: features() for lmp, every check and cost for
// OMPL), heads/iter (lmp's cheap per-motion estimates), cost (best survival risk found),
// bytes/node (heap growth during the solve over the tree size), nodes.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>
#include <lmp/nn/bf16_net.hpp>
#include <lmp/nn/initialise.hpp>
#include <lmp/nn/weights.hpp>
#include <lmp/planner/rrt.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/planner/sst.hpp>
#include <lmp/terrain/heightmap_io.hpp>
#include <lmp/terrain/obstacle_maps.hpp>
#include <lmp/terrain/terrain_families.hpp>

#ifdef LMP_BENCH_OMPL
#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#endif

// Heap bytes in use, for bytes per tree node.
namespace {
std::atomic<std::size_t> heap_in_use{0};
}  // namespace
void* operator new(std::size_t n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  heap_in_use += malloc_usable_size(p);
  return p;
}
void operator delete(void* p) noexcept {
  if (p) heap_in_use -= malloc_usable_size(p);
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
void* operator new(std::size_t n, std::align_val_t a) {
  const std::size_t align = std::max(std::size_t(a), sizeof(void*));
  void* p = std::aligned_alloc(align, (std::max<std::size_t>(n, 1) + align - 1) / align * align);
  if (!p) throw std::bad_alloc();
  heap_in_use += malloc_usable_size(p);
  return p;
}
void operator delete(void* p, std::align_val_t) noexcept { operator delete(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { operator delete(p); }

namespace {
using State = Eigen::Vector2d;
constexpr double cpu_budget = 1.0;  // seconds per run

// Risk per metre: a floor and a hill, plus a disc of radius 1.5 at (5, 5) that no motion may
// touch. p = exp(-risk integral), 0 through the disc.
struct RiskyDisc {
  using Features = char;
  [[nodiscard]] Features features(const State&) const { return 0; }
  [[nodiscard]] lmp::MotionEstimate estimate(Features, const State& a, const State& b) const {
    const State d = b - a;
    const double t = d.squaredNorm() > 0 ? std::clamp((State(5, 5) - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    if ((a + t * d - State(5, 5)).norm() < 1.5) return {0, 0};
    double risk = 0;
    for (int k = 0; k < 4; ++k) {
      const State p = a + d * ((k + 0.5) / 4);
      risk += 0.05 + 0.5 * std::exp(-0.5 * (p - State(3, 7)).squaredNorm());
    }
    return {std::exp(-risk / 4 * d.norm()), d.norm()};
  }
};

// Burns `seconds` of this thread's CPU time (not wall time: the busy cost stays the same on a
// loaded machine, like a network evaluation's).
void spin(double seconds) {
  const double end = lmp::thread_cpu_seconds() + seconds;
  while (lmp::thread_cpu_seconds() < end) {
  }
}

// RiskyDisc with a busy cost per features() call: the expensive trunk of a CNN.
template <int Microseconds>
struct Busy : RiskyDisc {
  [[nodiscard]] Features features(const State& q) const {
    spin(Microseconds * 1e-6);
    return RiskyDisc::features(q);
  }
};

// Control motions in a 2 m x 2 m room split at y = 1 by a 0.1 m wall with a 0.3 m opening: a 1 s
// control fails if its arc (20 samples) enters the wall.
struct DoorRoom {
  using Features = char;
  [[nodiscard]] Features features(const lmp::Pose2<double>&) const { return 0; }
  [[nodiscard]] lmp::MotionEstimate estimate(Features, const lmp::Pose2<double>& q, const lmp::Twist& u) const {
    for (int k = 1; k <= 20; ++k) {
      const auto p = lmp::unicycle_arc(q, u, k / 20.0);
      if (std::abs(p.y - 1.0) < 0.05 && std::abs(p.x - 1.0) > 0.15) return {0, 1};
    }
    return {1, 1};
  }
};
template <int Microseconds>
struct BusyDoorRoom : DoorRoom {
  [[nodiscard]] Features features(const lmp::Pose2<double>& q) const {
    spin(Microseconds * 1e-6);
    return DoorRoom::features(q);
  }
};
const lmp::Pose2<double> room_start{1.0, 0.4, 1.5707963};
const lmp::Goal<lmp::Pose2<double>> room_goal{{1.0, 1.6, 0}, 0.1};
lmp::UnicycleSystem room() { return lmp::UnicycleSystem(lmp::Se2Space<double>(lmp::Box<double, 2>({0, 0}, {2, 2}), 0.5)); }

const lmp::Goal<State> goal{{9, 9}, 0.3};
const State start(1, 1);
lmp::R2Space<double> plane() { return lmp::R2Space<double>(lmp::Box<double, 2>({0, 0}, {10, 10})); }

void report(benchmark::State& state, const lmp::PlannerStats& s, double cpu, double cost, std::size_t bytes) {
  const double iterations = double(s.iterations);
  state.counters["iters/s"] = iterations / cpu;
  state.counters["calls/iter"] = double(s.features_calls) / iterations;
  state.counters["heads/iter"] = double(s.estimate_calls) / iterations;
  state.counters["cost"] = cost;
  state.counters["nodes"] = double(s.tree_size);
  state.counters["bytes/node"] = double(bytes) / double(s.tree_size);
}

template <class Model>
void lmp_rrt(benchmark::State& state) {
  // An unreachable goal (in the disc) keeps Rrt, which stops at its first solution, busy.
  for (auto _ : state) {
    const std::size_t heap0 = heap_in_use;
    lmp::Rrt<lmp::R2Space<double>, Model, lmp::SurvivalRisk> planner(
        plane(), Model{}, {}, {.range = 0.45, .tau = 0.5, .budget = {.max_cpu_seconds = cpu_budget}});
    const double cpu0 = lmp::thread_cpu_seconds();
    const auto plan = planner.solve(start, {{5, 5}, 0.3});
    report(state, plan.stats, lmp::thread_cpu_seconds() - cpu0, plan.cost, heap_in_use - heap0);
  }
}

template <class Model>
void lmp_rrt_star(benchmark::State& state) {
  for (auto _ : state) {
    const std::size_t heap0 = heap_in_use;
    lmp::RrtStar<lmp::R2Space<double>, Model, lmp::SurvivalRisk> planner(
        plane(), Model{}, {}, {.range = 0.45, .tau = 0.5, .budget = {.max_cpu_seconds = cpu_budget}});
    const double cpu0 = lmp::thread_cpu_seconds();
    const auto plan = planner.solve(start, goal);
    report(state, plan.stats, lmp::thread_cpu_seconds() - cpu0, plan.cost, heap_in_use - heap0);
  }
}

// lmp's Sst with K controls per iteration (K = 1 is OMPL's SST: one random control).
template <class Model, int K>
void lmp_sst(benchmark::State& state) {
  for (auto _ : state) {
    const std::size_t heap0 = heap_in_use;
    lmp::Sst<lmp::UnicycleSystem, Model, lmp::EdgeCount> planner(
        room(), Model{}, {}, {.controls = K, .tau = 0.5, .budget = {.max_cpu_seconds = cpu_budget}});
    const double cpu0 = lmp::thread_cpu_seconds();
    const auto plan = planner.solve(room_start, room_goal);
    report(state, plan.stats, lmp::thread_cpu_seconds() - cpu0, plan.cost, heap_in_use - heap0);
  }
}

#ifdef LMP_BENCH_OMPL
namespace ob = ompl::base;
namespace og = ompl::geometric;

State vec(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

// Runs an OMPL planner for the CPU budget; returns the CPU seconds it took.
double solve_for_cpu_budget(ob::Planner& planner) {
  const double cpu0 = lmp::thread_cpu_seconds();
  planner.solve(ob::PlannerTerminationCondition([&] { return lmp::thread_cpu_seconds() - cpu0 >= cpu_budget; }));
  return lmp::thread_cpu_seconds() - cpu0;
}

// One full model call, counted.
template <class Model>
struct Counted {
  Model model;
  mutable std::size_t calls = 0;
  lmp::MotionEstimate operator()(const ob::State* a, const ob::State* b) const {
    ++calls;
    const State qa = vec(a), qb = vec(b);
    return model.estimate(model.features(qa), qa, qb);
  }
};

template <class Model>
class ModelValidator : public ob::MotionValidator {
 public:
  ModelValidator(const ob::SpaceInformationPtr& si, std::shared_ptr<Counted<Model>> model)
      : ob::MotionValidator(si), model_(std::move(model)) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = (*model_)(a, b).success > 0.5;
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last) const override {
    const bool ok = checkMotion(a, b);
    if (!ok) {
      si_->copyState(last.first, a);
      last.second = 0;
    }
    return ok;
  }

 private:
  std::shared_ptr<Counted<Model>> model_;
};

template <class Model>
class RiskObjective : public ob::OptimizationObjective {
 public:
  RiskObjective(const ob::SpaceInformationPtr& si, std::shared_ptr<Counted<Model>> model)
      : ob::OptimizationObjective(si), model_(std::move(model)) {}
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    const double p = (*model_)(a, b).success;
    return ob::Cost(lmp::SurvivalRisk{}({p, 0}, 0));
  }

 private:
  std::shared_ptr<Counted<Model>> model_;
};

// Counts the planner's iterations: every iteration draws one uniform sample or one goal sample.
class CountingSampler : public ob::StateSampler {
 public:
  CountingSampler(const ob::StateSpace* space, std::size_t& count)
      : ob::StateSampler(space), inner_(space->allocDefaultStateSampler()), count_(count) {}
  void sampleUniform(ob::State* s) override { ++count_, inner_->sampleUniform(s); }
  void sampleUniformNear(ob::State* s, const ob::State* near, double d) override { inner_->sampleUniformNear(s, near, d); }
  void sampleGaussian(ob::State* s, const ob::State* mean, double sd) override { inner_->sampleGaussian(s, mean, sd); }

 private:
  ob::StateSamplerPtr inner_;
  std::size_t& count_;
};

template <class Planner, class Model>
void ompl_planner(benchmark::State& state, bool reachable) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  for (auto _ : state) {
    const std::size_t heap0 = heap_in_use;
    std::size_t samples = 0;
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    space->setBounds(0, 10);
    space->setStateSamplerAllocator([&](const ob::StateSpace* s) { return std::make_shared<CountingSampler>(s, samples); });
    auto si = std::make_shared<ob::SpaceInformation>(space);
    auto model = std::make_shared<Counted<Model>>();
    si->setStateValidityChecker([](const ob::State*) { return true; });
    si->setMotionValidator(std::make_shared<ModelValidator<Model>>(si, model));
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> s(space), g(space);
    s[0] = start.x(), s[1] = start.y();
    const State target = reachable ? goal.state : State(5, 5);
    g[0] = target.x(), g[1] = target.y();
    pdef->setStartAndGoalStates(s, g, goal.tolerance);
    pdef->setOptimizationObjective(std::make_shared<RiskObjective<Model>>(si, model));
    auto planner = std::make_shared<Planner>(si);
    planner->setRange(0.45);
    planner->setGoalBias(0.05);
    planner->setProblemDefinition(pdef);
    planner->setup();
    const double cpu = solve_for_cpu_budget(*planner);
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    lmp::PlannerStats stats;
    stats.iterations = std::size_t(double(samples) / (1 - 0.05));  // goal samples are not counted
    if constexpr (std::is_same_v<Planner, og::RRTstar>) stats.iterations = planner->numIterations();
    stats.features_calls = model->calls;
    stats.tree_size = data.numVertices();
    double cost = std::numeric_limits<double>::infinity();
    if (pdef->hasExactSolution()) cost = pdef->getSolutionPath()->cost(pdef->getOptimizationObjective()).value();
    report(state, stats, cpu, cost, heap_in_use - heap0);
  }
}
#endif

#ifdef LMP_BENCH_OMPL
namespace oc = ompl::control;

// Counts OMPL SST's iterations: each draws one control.
class CountingControlSampler : public oc::ControlSampler {
 public:
  CountingControlSampler(const oc::ControlSpace* space, std::size_t& count)
      : oc::ControlSampler(space), inner_(space->allocDefaultControlSampler()), count_(count) {}
  void sample(oc::Control* c) override { ++count_, inner_->sample(c); }

 private:
  oc::ControlSamplerPtr inner_;
  std::size_t& count_;
};

class UnitEdges : public ob::OptimizationObjective {
 public:
  using ob::OptimizationObjective::OptimizationObjective;
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State*, const ob::State*) const override { return ob::Cost(1); }
};

// OMPL's control SST on the same room and model: the propagator makes one full model call per
// control and marks an infeasible motion's end out of bounds, so that OMPL discards it.
template <class Model>
void ompl_sst(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  for (auto _ : state) {
    const std::size_t heap0 = heap_in_use;
    std::size_t samples = 0, calls = 0;
    auto space = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0), bounds.setHigh(2);
    space->setBounds(bounds);
    auto controls = std::make_shared<oc::RealVectorControlSpace>(space, 2);
    ob::RealVectorBounds limits(2);
    limits.setLow(0, -0.08), limits.setHigh(0, 0.08), limits.setLow(1, -0.5), limits.setHigh(1, 0.5);
    controls->setBounds(limits);
    controls->setControlSamplerAllocator(
        [&](const oc::ControlSpace* cs) { return std::make_shared<CountingControlSampler>(cs, samples); });
    auto si = std::make_shared<oc::SpaceInformation>(space, controls);
    const Model model;
    si->setStatePropagator([&](const ob::State* from, const oc::Control* c, double, ob::State* to) {
      const auto* s = from->as<ob::SE2StateSpace::StateType>();
      const double* u = c->as<oc::RealVectorControlSpace::ControlType>()->values;
      const lmp::Pose2<double> q{s->getX(), s->getY(), s->getYaw()};
      const lmp::Twist twist{u[0] < 0 ? -0.08 : 0.08, u[1]};  // v is +-8 cm/s, as lmp samples it
      ++calls;
      const bool feasible = model.estimate(model.features(q), q, twist).success > 0.5;
      const auto end = lmp::unicycle_arc(q, twist, 1.0);
      auto* t = to->as<ob::SE2StateSpace::StateType>();
      t->setXY(feasible ? end.x : -1.0, end.y);
      t->setYaw(end.theta);
    });
    si->setStateValidityChecker([&](const ob::State* s) { return si->satisfiesBounds(s); });
    si->setPropagationStepSize(1.0);
    si->setMinMaxControlDuration(1, 1);
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::SE2StateSpace> s(space), g(space);
    s->setXY(room_start.x, room_start.y), s->setYaw(room_start.theta);
    g->setXY(room_goal.state.x, room_goal.state.y), g->setYaw(0);
    pdef->setStartAndGoalStates(s, g, room_goal.tolerance);
    pdef->setOptimizationObjective(std::make_shared<UnitEdges>(si));
    auto planner = std::make_shared<oc::SST>(si);
    planner->setSelectionRadius(0.2);
    planner->setPruningRadius(0.1);
    planner->setGoalBias(0.05);
    planner->setProblemDefinition(pdef);
    planner->setup();
    const double cpu = solve_for_cpu_budget(*planner);
    oc::PlannerData data(si);
    planner->getPlannerData(data);
    lmp::PlannerStats stats;
    stats.iterations = samples;
    stats.features_calls = calls;
    stats.tree_size = data.numVertices();
    const double cost = pdef->hasExactSolution() ? double(pdef->getSolutionPath()->as<oc::PathControl>()->getControlCount())
                                                 : std::numeric_limits<double>::infinity();
    report(state, stats, cpu, cost, heap_in_use - heap0);
  }
}
#endif

// With the RoverNet: the paper's 120 s tree of 10,000 edges. tau = 0 so that every in-range
// motion joins the tree whatever the (untrained) weights say: the network's work is the same.
void lmp_rrt_star_rovernet(benchmark::State& state) {
  using Setup = lmp::RoverSetup;
  auto net = std::make_shared<Setup::Net>();
  lmp::nn::initialise(*net, 1);
  auto map = std::make_shared<const lmp::Heightmap>(
      lmp::generate_terrain({.family = lmp::TerrainFamily::bumps, .size = 10, .cells = 500, .seed = 3}));
  for (auto _ : state) {
    const std::size_t heap0 = heap_in_use;
    lmp::RrtStar<Setup::Space, Setup::Model, lmp::SurvivalRisk> planner(
        plane(), Setup::Model(net, map, Setup::geometry), {},
        {.range = 0.45, .tau = 0.0, .budget = {.max_iterations = std::size_t(state.range(0))}});
    const double cpu0 = lmp::thread_cpu_seconds();
    const auto plan = planner.solve(start, {{9, 9}, 0.3});
    const double cpu = lmp::thread_cpu_seconds() - cpu0;
    report(state, plan.stats, cpu, plan.cost, heap_in_use - heap0);
    state.counters["cpu_s"] = cpu;
    state.counters["cpu_s/10k_nodes"] = cpu / double(plan.stats.tree_size) * 1e4;
  }
}

// The SE(2) rover as it plans for real: its own trained RoverNet (models/rover-se2.safetensors)
// and tau, rewires that re-estimate children, on the held-out map maps/holes-10m.png, until the
// tree holds the first argument's nodes; the trunk in float or bfloat16; RRT*'s shrinking radius
// (min_radius 0) or the setup's rewiring within the whole range (the second argument, in cm).
template <class Net>
void lmp_rrt_star_rovernet_se2(benchmark::State& state) {
  using Setup = lmp::RoverSe2Setup;
  Setup::Net trained;
  lmp::nn::load_weights(trained, std::filesystem::path(LMP_SOURCE_DIR) / "models/rover-se2.safetensors");
  if constexpr (!std::is_same_v<Net, Setup::Net>) {
    if (!Net::accelerated()) return state.SkipWithError("this CPU lacks AVX-512 BF16");
  }
  const auto net = std::make_shared<const Net>(trained);
  auto map = std::make_shared<const lmp::Heightmap>(lmp::read_heightmap(
      std::filesystem::path(LMP_SOURCE_DIR) / "maps/holes-10m.png", {.resolution = 0.02, .height_scale = 0.18}));
  const lmp::TravelHeadingSpace<double> space(lmp::Box<double, 2>({0.7, 0.7}, {9.3, 9.3}));
  const auto nodes = std::size_t(state.range(0));
  for (auto _ : state) {
    const std::size_t heap0 = heap_in_use;
    lmp::RrtStar<Setup::Space, lmp::CnnModel<Net, lmp::PoseTargets>, lmp::SurvivalRisk> planner(
        space, lmp::CnnModel<Net, lmp::PoseTargets>(net, map, Setup::geometry), {},
        {.range = Setup::range,
         .tau = Setup::tau,
         .min_radius = double(state.range(1)) / 100,
         .budget = {.max_iterations = 10 * nodes, .max_tree_size = nodes}});
    const double cpu0 = lmp::thread_cpu_seconds();
    const auto plan = planner.solve({1, 1, 0}, {{9, 9, 0}, Setup::goal_tolerance});
    const double cpu = lmp::thread_cpu_seconds() - cpu0;
    if (plan.stats.tree_size != nodes) return state.SkipWithError("the tree has too few nodes after 10 iterations per node");
    report(state, plan.stats, cpu, plan.cost, heap_in_use - heap0);
    state.counters["cpu_s"] = cpu;
    state.counters["rewires/node"] = double(plan.stats.rewires) / double(nodes);
  }
}

// SST with the DiffDriveNet through the paper's door (untrained weights, tau = 0: the work of
// the network is the same whatever it predicts).
void lmp_sst_diffdrivenet(benchmark::State& state) {
  using Setup = lmp::DiffDriveSetup;
  auto net = std::make_shared<Setup::Net>();
  lmp::nn::initialise(*net, 1);
  auto map = std::make_shared<const lmp::Heightmap>(lmp::door_map({}));
  for (auto _ : state) {
    const std::size_t heap0 = heap_in_use;
    lmp::Sst<Setup::System, Setup::Model, lmp::EdgeCount> planner(
        Setup::System(Setup::Space(lmp::Box<double, 2>({0, 0}, {5, 5}), Setup::heading_weight)),
        Setup::Model(net, map, Setup::geometry), {}, {.tau = 0.0, .budget = {.max_cpu_seconds = cpu_budget}});
    const double cpu0 = lmp::thread_cpu_seconds();
    const auto plan = planner.solve({1.5, 4.0, -1.5708}, {{4.0, 2.0, 0.0}, 0.1});
    report(state, plan.stats, lmp::thread_cpu_seconds() - cpu0, plan.cost, heap_in_use - heap0);
  }
}
}  // namespace

#define LMP_PLANNER_BENCH(fn, ...) BENCHMARK_TEMPLATE(fn, __VA_ARGS__)->Iterations(1)->Unit(benchmark::kMillisecond)
LMP_PLANNER_BENCH(lmp_rrt, RiskyDisc);
LMP_PLANNER_BENCH(lmp_rrt, Busy<1>);
LMP_PLANNER_BENCH(lmp_rrt, Busy<100>);
LMP_PLANNER_BENCH(lmp_rrt_star, RiskyDisc);
LMP_PLANNER_BENCH(lmp_rrt_star, Busy<1>);
LMP_PLANNER_BENCH(lmp_rrt_star, Busy<100>);
#ifdef LMP_BENCH_OMPL
void ompl_rrt(benchmark::State& state, auto model) {
  ompl_planner<og::RRT, decltype(model)>(state, false);
}
void ompl_rrt_star(benchmark::State& state, auto model) {
  ompl_planner<og::RRTstar, decltype(model)>(state, true);
}
BENCHMARK_CAPTURE(ompl_rrt, RiskyDisc, RiskyDisc{})->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ompl_rrt, Busy<1>, Busy<1>{})->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ompl_rrt, Busy<100>, Busy<100>{})->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ompl_rrt_star, RiskyDisc, RiskyDisc{})->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ompl_rrt_star, Busy<1>, Busy<1>{})->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ompl_rrt_star, Busy<100>, Busy<100>{})->Iterations(1)->Unit(benchmark::kMillisecond);
#endif
LMP_PLANNER_BENCH(lmp_sst, DoorRoom, 1);
LMP_PLANNER_BENCH(lmp_sst, BusyDoorRoom<100>, 1);
LMP_PLANNER_BENCH(lmp_sst, DoorRoom, 10);
LMP_PLANNER_BENCH(lmp_sst, BusyDoorRoom<100>, 10);
#ifdef LMP_BENCH_OMPL
BENCHMARK_TEMPLATE(ompl_sst, DoorRoom)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(ompl_sst, BusyDoorRoom<100>)->Iterations(1)->Unit(benchmark::kMillisecond);
#endif
BENCHMARK(lmp_rrt_star_rovernet)->Arg(10'500)->Iterations(1)->Unit(benchmark::kMillisecond);
using RoverNet = lmp::RoverSe2Setup::Net;
constexpr long whole_range = long(lmp::RoverSe2Setup::min_radius * 100 + 0.5);
BENCHMARK_TEMPLATE(lmp_rrt_star_rovernet_se2, RoverNet)
    ->Args({10'000, 0})
    ->Args({10'000, whole_range})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(lmp_rrt_star_rovernet_se2, lmp::nn::Bf16Net<RoverNet>)
    ->Args({10'000, 0})
    ->Args({10'000, whole_range})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(lmp_sst_diffdrivenet)->Iterations(1)->Unit(benchmark::kMillisecond);
