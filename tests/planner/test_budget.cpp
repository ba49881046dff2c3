// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Termination: every limit (iterations, tree size, wall and CPU time, first solution) alone and
// in combination, stop requests from another thread and progress reports, the same for all three
// planners. Time limits run on a clock that the model
// advances by 1 ms per estimate, so that where a run ends is exact whatever the machine's speed.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <stop_token>
#include <thread>
#include <vector>

#include <lmp/cost/edge_costs.hpp>
#include <lmp/planner/rrt.hpp>
#include <lmp/planner/rrt_star.hpp>
#include <lmp/planner/sst.hpp>

#include "fixtures/disc_world.hpp"
#include "fixtures/wall_world.hpp"

namespace {
/// A clock that moves only when told; its CPU time runs at `cpu_rate` of its wall time.
class ManualClock final : public lmp::PlanningClock {
 public:
  explicit ManualClock(double cpu_rate = 1) : cpu_rate_(cpu_rate) {}
  void advance(double seconds) { now_ += seconds; }
  [[nodiscard]] double wall_seconds() const override { return now_; }
  [[nodiscard]] double cpu_seconds() const override { return cpu_rate_ * now_; }

 private:
  double now_ = 1000;  // any origin
  double cpu_rate_;
};

constexpr double tick = 0.001;  ///< model time per estimate

/// A test model whose every estimate takes `tick` seconds of `clock` (the batched form, if the
/// model has one, is hidden, so every estimate passes here).
template <class Model>
struct Ticking : Model {
  ManualClock* clock = nullptr;
  template <class State, class Motion>
  [[nodiscard]] lmp::MotionEstimate estimate(typename Model::Features f, const State& q, const Motion& m) const {
    if (clock) clock->advance(tick);
    return Model::estimate(f, q, m);
  }
};

// Each planner on a problem it cannot solve (goal in the disc / behind a closed wall) or can.
struct RrtCase {
  static auto run(const lmp::Budget& budget, bool solvable, ManualClock* clock = nullptr) {
    Ticking<lmp::test::DiscModel> model;
    model.clock = clock;
    lmp::Rrt<lmp::R2Space<double>, Ticking<lmp::test::DiscModel>, lmp::PathLength> p(lmp::test::disc_world_space(), model,
                                                                                      {}, {.budget = budget});
    return p.solve({1, 1}, {solvable ? Eigen::Vector2d(9, 9) : Eigen::Vector2d(5, 5), 0.3});
  }
};
struct RrtStarCase {
  static auto run(const lmp::Budget& budget, bool solvable, ManualClock* clock = nullptr) {
    Ticking<lmp::test::DiscModel> model;
    model.clock = clock;
    lmp::RrtStar<lmp::R2Space<double>, Ticking<lmp::test::DiscModel>, lmp::PathLength> p(lmp::test::disc_world_space(),
                                                                                          model, {}, {.budget = budget});
    return p.solve({1, 1}, {solvable ? Eigen::Vector2d(9, 9) : Eigen::Vector2d(5, 5), 0.3});
  }
};
struct SstCase {
  static auto run(const lmp::Budget& budget, bool solvable, ManualClock* clock = nullptr) {
    Ticking<lmp::test::WallModel> model;
    model.opening = solvable ? 0.3 : 0.0;
    model.clock = clock;
    lmp::Sst<lmp::UnicycleSystem, Ticking<lmp::test::WallModel>, lmp::EdgeCount> p(lmp::test::room_system(), model, {},
                                                                                   {.budget = budget});
    return p.solve({1.0, 0.4, 1.5707963}, {{1.0, 1.6, 0}, 0.1});
  }
};

/// The time of every check a run made, from a progress report before each iteration.
struct Checks {
  std::vector<lmp::PlanningProgress> reports;
  lmp::Budget watch(lmp::Budget b, ManualClock& clock) {
    b.clock = &clock;
    b.progress_every = 1;
    b.on_progress = [this](const lmp::PlanningProgress& p) { reports.push_back(p); };
    return b;
  }
};
}  // namespace

TEST_CASE_TEMPLATE("budgets: iterations, wall time, CPU time, first solution, and the first of several to end",
                   Case, RrtCase, RrtStarCase, SstCase) {
  // Iterations alone: exactly that many.
  CHECK(Case::run({.max_iterations = 777}, false).stats.iterations == 777);
  SUBCASE("tree size alone: exactly that many nodes, after more iterations than nodes") {
    const auto plan = Case::run({.max_iterations = 1'000'000, .max_tree_size = 300}, false);  // a bound, if it never grows
    CHECK(plan.stats.tree_size == 300);
    CHECK(plan.stats.iterations > 300);
    // The iteration that added the 300th node was the last.
    CHECK(Case::run({.max_iterations = plan.stats.iterations - 1}, false).stats.tree_size < 300);
  }
  SUBCASE("wall time alone ends the run at the first check past the limit") {
    ManualClock clock;
    Checks checks;
    const auto plan = Case::run(checks.watch({.max_wall_seconds = 0.1}, clock), false, &clock);
    REQUIRE(checks.reports.size() >= 2);
    CHECK(checks.reports.back().seconds >= 0.1);
    CHECK(checks.reports[checks.reports.size() - 2].seconds < 0.1);
    CHECK(checks.reports.back().iterations == plan.stats.iterations);
    CHECK(plan.stats.seconds == checks.reports.back().seconds);
    // Every estimate took one tick: the time is the model's time, to rounding.
    CHECK(plan.stats.seconds == doctest::Approx(double(plan.stats.estimate_calls) * tick));
  }
  SUBCASE("CPU time alone: a CPU at half the wall's rate ends at twice the wall time") {
    ManualClock clock(0.5);
    Checks checks;
    Case::run(checks.watch({.max_cpu_seconds = 0.05}, clock), false, &clock);
    REQUIRE(checks.reports.size() >= 2);
    CHECK(checks.reports.back().seconds >= 0.1);
    CHECK(checks.reports[checks.reports.size() - 2].seconds < 0.1);
  }
  SUBCASE("the first of several limits ends the run") {
    ManualClock clock;
    CHECK(Case::run({.max_iterations = 50, .max_wall_seconds = 100, .max_cpu_seconds = 100, .clock = &clock}, false, &clock)
              .stats.iterations == 50);
    Checks checks;
    const auto plan = Case::run(checks.watch({.max_iterations = 100'000'000, .max_wall_seconds = 0.05,
                                              .max_cpu_seconds = 100}, clock), false, &clock);
    CHECK(plan.stats.iterations < 100'000'000);
    CHECK(checks.reports.back().seconds >= 0.05);
    CHECK(checks.reports[checks.reports.size() - 2].seconds < 0.05);
  }
  SUBCASE("the first solution ends the run, sooner than the full budget") {
    ManualClock clock;
    const auto first = Case::run({.max_iterations = 200'000, .stop_at_first_solution = true, .clock = &clock}, true, &clock);
    REQUIRE(first.solved);
    CHECK(first.stats.iterations < 200'000);
    CHECK(first.stats.first_solution_seconds <= first.stats.seconds);
    CHECK(first.stats.first_solution_seconds > 0);
    CHECK(first.stats.cost_trace.back().iteration == first.stats.iterations);  // found in the last iteration
  }
}

TEST_CASE_TEMPLATE("threads: budgets: a stop requested from another thread ends the run within one iteration, with the best path so far",
                   Case, RrtCase, RrtStarCase, SstCase) {
  // At iteration 400 the planner's progress callback asks another thread to stop it and waits
  // until it has: the run must end before iteration 401.
  std::stop_source source;
  std::atomic<bool> asked{false};
  std::thread stopper([&] {
    while (!asked.load()) std::this_thread::yield();
    source.request_stop();
  });
  std::vector<lmp::PlanningProgress> reports;
  lmp::Budget budget{.max_iterations = 100'000, .stop = source.get_token(), .progress_every = 400};  // a lost stop runs on to 100,000
  budget.on_progress = [&](const lmp::PlanningProgress& p) {
    reports.push_back(p);
    if (p.iterations == 400) {
      asked = true;
      while (!source.stop_requested()) std::this_thread::yield();
    }
  };
  const auto plan = Case::run(budget, true);
  asked = true;  // so that the stopper ends even if the planner never asked (a failing run)
  stopper.join();
  CHECK(plan.stats.iterations == 400);
  REQUIRE(reports.size() == 1);  // the report at 400 is the last: the run ended there
  CHECK(reports.back().best_cost == plan.cost);
  CHECK(reports.back().tree_size == plan.stats.tree_size);
  // The same seed run for 400 iterations gives the same plan: the stop lost nothing.
  const auto same = Case::run({.max_iterations = 400}, true);
  CHECK(same.solved == plan.solved);
  CHECK(same.cost == plan.cost);
  CHECK(same.states.size() == plan.states.size());
}

TEST_CASE_TEMPLATE("budgets: progress reports every N iterations and once at the end", Case, RrtCase, RrtStarCase, SstCase) {
  std::vector<lmp::PlanningProgress> reports;
  const auto plan = Case::run({.max_iterations = 1050,
                               .on_progress = [&](const lmp::PlanningProgress& p) { reports.push_back(p); },
                               .progress_every = 100},
                              true);
  REQUIRE(reports.size() == 11);
  for (std::size_t k = 0; k < 10; ++k) CHECK(reports[k].iterations == 100 * (k + 1));
  CHECK(reports.back().iterations == 1050);
  CHECK(reports.back().best_cost == plan.cost);
  for (std::size_t k = 1; k < reports.size(); ++k) {
    CHECK(reports[k].best_cost <= reports[k - 1].best_cost);
    CHECK(reports[k].seconds >= reports[k - 1].seconds);
  }
}

TEST_CASE("budgets: the system clocks end real runs (coarse: margins that hold under sanitizers)") {
  const auto t0 = std::chrono::steady_clock::now();
  const auto plan = RrtCase::run({.max_wall_seconds = 0.1}, false);
  CHECK(plan.stats.seconds >= 0.1);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 10);
  const double cpu0 = lmp::thread_cpu_seconds();
  (void)RrtCase::run({.max_cpu_seconds = 0.1}, false);
  CHECK(lmp::thread_cpu_seconds() - cpu0 >= 0.1);
}
