// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <bit>
#include <cstdlib>
#include <vector>

#include <lmp/experiment/paired.hpp>
#include <lmp/experiment/paths.hpp>
#include <lmp/sim/failure.hpp>

using namespace lmp::experiment;

namespace {

// A solved trial with these predictions, run until the first motion of `ran` that failed.
PathTrial trial(std::vector<double> predicted, std::vector<bool> ran) {
  PathTrial t;
  t.solved = true;
  for (std::size_t k = 0; k <= predicted.size(); ++k) t.path.push_back({double(k), 0.0});
  t.predicted_success = predicted;
  t.predicted_duration.assign(predicted.size(), 2.0);
  t.run.planned = predicted.size();
  for (const bool ok : ran) t.run.segments.push_back({ok, ok ? 0 : 1, 2.0, {0, 0, 0}});
  return t;
}

}  // namespace

TEST_CASE("path experiment: counts, mean predicted success and motions by place, by hand") {
  const std::vector<PathTrial> trials{
      trial({0.5, 0.9, 0.8}, {false}),  // fails at its first motion
      trial({1.0, 0.5, 0.5, 1.0}, {true, true, true, true}),  // succeeds
      trial({0.8, 0.5}, {true, false}),  // fails at its last motion
      trial({0.9}, {true}),  // one motion: a first one, not a last
      trial({0.9, 0.6, 0.9}, {true, false}),  // fails on the way
      PathTrial{},  // not solved
  };
  const PathReport r = analyse(trials);
  CHECK(r.trials == 6);
  CHECK(r.solved == 5);
  CHECK(r.succeeded == 2);
  CHECK(r.executed_success_rate() == doctest::Approx(0.4));
  // Path predictions 0.36, 0.25, 0.4, 0.9, 0.486.
  CHECK(r.mean_predicted_path_success == doctest::Approx((0.36 + 0.25 + 0.4 + 0.9 + 0.486) / 5));
  // Run motions: first 0.5 (failed), 1.0, 0.8, 0.9, 0.9; middle 0.5, 0.5, 0.6 (failed); last
  // 1.0, 0.5 (failed). The last motion planned, not the last one run.
  CHECK(r.first_motions.count == 5);
  CHECK(r.first_motions.failures == 1);
  CHECK(r.first_motions.mean_predicted == doctest::Approx((0.5 + 1.0 + 0.8 + 0.9 + 0.9) / 5));
  CHECK(r.middle_motions.count == 3);
  CHECK(r.middle_motions.failures == 1);
  CHECK(r.middle_motions.mean_predicted == doctest::Approx((0.5 + 0.5 + 0.6) / 3));
  CHECK(r.last_motions.count == 2);
  CHECK(r.last_motions.failures == 1);
  CHECK(r.last_motions.mean_predicted == doctest::Approx(0.75));
  // Table I counts the motions that ran and the solved paths.
  CHECK(r.motions.count == 10);
  CHECK(r.motions.successes == 7);
  CHECK(r.paths.count == 5);
  CHECK(r.paths.successes == 2);
  const auto j = report_json(r, trials, lmp::sim::failure_names);
  CHECK(j["mean_predicted_path_success"].get<double>() == doctest::Approx(0.4792));
  CHECK(j["motions_by_place"]["last"]["failures"].get<int>() == 1);
  CHECK(j["motions_by_place"]["first"]["count"].get<int>() == 5);
}

TEST_CASE("path experiment: the sign test against every outcome of n fair coins, and by hand") {
  // Brute force: the share of the 2^n outcomes at least as far from n/2 as a split of a to b.
  for (std::size_t n = 0; n <= 12; ++n) {
    for (std::size_t a = 0; a <= n; ++a) {
      std::size_t extreme = 0;
      for (unsigned outcome = 0; outcome < (1u << n); ++outcome) {
        const auto heads = std::size_t(std::popcount(outcome));
        const long d = std::labs(2 * long(heads) - long(n)), da = std::labs(2 * long(a) - long(n));
        extreme += d >= da;
      }
      CAPTURE(n);
      CAPTURE(a);
      CHECK(sign_test_p(a, n - a) == doctest::Approx(double(extreme) / double(1u << n)).epsilon(1e-12));
    }
  }
  CHECK(sign_test_p(5, 9) == doctest::Approx(2.0 * (1 + 14 + 91 + 364 + 1001 + 2002) / 16384));
  CHECK(sign_test_p(0, 6) == doctest::Approx(2.0 / 64));
  CHECK(sign_test_p(400, 500) == doctest::Approx(9.564441369189461e-4).epsilon(1e-9));  // exact (Python's integers); in logs here
}

TEST_CASE("path experiment: two models on the pairs both solve, by hand") {
  const PathTrial won = trial({0.9}, {true}), lost = trial({0.9}, {false}), unsolved{};
  const std::vector<PathTrial> cnn{won, won, lost, won, unsolved, won};
  const std::vector<PathTrial> geometric{won, lost, lost, unsolved, won, lost};
  const PairedSuccess s = paired_success(cnn, geometric);
  CHECK(s.pairs == 4);  // pairs 0, 1, 2, 5
  CHECK(s.first_succeeded == 3);
  CHECK(s.second_succeeded == 1);
  CHECK(s.only_first == 2);
  CHECK(s.only_second == 0);
  CHECK(s.sign_test_p == doctest::Approx(0.5));  // 2 of 2: 2 * 1/4
  CHECK_THROWS_AS((void)paired_success(cnn, std::vector<PathTrial>(2)), lmp::Error);
}
