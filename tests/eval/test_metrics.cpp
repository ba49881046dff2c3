// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <vector>

#include <lmp/eval/metrics.hpp>
#include <lmp/random.hpp>

TEST_CASE("roc_auc equals brute-force pair counting, ties included") {
  lmp::Rng rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    CAPTURE(trial);
    const std::size_t n = 2 + lmp::uniform_index(rng, 60);
    std::vector<double> scores(n);
    std::vector<bool> labels(n);
    for (std::size_t i = 0; i < n; ++i) {
      scores[i] = double(lmp::uniform_index(rng, 8)) / 8;  // coarse: many ties
      labels[i] = lmp::uniform01(rng) < 0.4;
    }
    labels[0] = 1;
    labels[1] = 0;
    double wins = 0, pairs = 0;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if (!labels[i] || labels[j]) continue;
        pairs += 1;
        wins += scores[i] > scores[j] ? 1.0 : scores[i] == scores[j] ? 0.5 : 0.0;
      }
    }
    CHECK(lmp::roc_auc(scores, labels) == doctest::Approx(wins / pairs));
  }
}

TEST_CASE("roc_auc: perfect, reversed and invalid inputs") {
  const std::vector<double> s{0.1, 0.2, 0.8, 0.9};
  const std::vector<bool> good{false, false, true, true};
  const std::vector<bool> bad{true, true, false, false};
  const std::vector<bool> one_class{true, true, true, true};
  CHECK(lmp::roc_auc(s, good) == 1.0);
  CHECK(lmp::roc_auc(s, bad) == 0.0);
  CHECK_THROWS_AS(lmp::roc_auc(s, one_class), lmp::Error);
  const std::vector<double> with_nan{0.1, NAN, 0.3, 0.4};
  CHECK_THROWS_AS(lmp::roc_auc(with_nan, good), lmp::Error);
}

TEST_CASE("calibration: bins, observed rates and the expected calibration error on a hand-made example") {
  // Scores 0.1 (x4, one positive), 0.9 (x4, three positive) and 1.0 (x2, both positive).
  const std::vector<double> scores{0.1, 0.1, 0.1, 0.1, 0.9, 0.9, 0.9, 0.9, 1.0, 1.0};
  const std::vector<bool> labels{true, false, false, false, true, true, true, false, true, true};
  const auto table = lmp::calibration(scores, labels, 10);
  REQUIRE(table.size() == 10);
  CHECK(table[1].count == 4);
  CHECK(table[1].observed == doctest::Approx(0.25));
  CHECK(table[9].count == 6);  // 0.9 and 1.0 share the last bin
  CHECK(table[9].mean_predicted == doctest::Approx((4 * 0.9 + 2 * 1.0) / 6));
  CHECK(table[9].observed == doctest::Approx(5.0 / 6));
  // ECE = (4 |0.25 - 0.1| + 6 |5/6 - 0.9333|) / 10
  CHECK(lmp::expected_calibration_error(table) == doctest::Approx((4 * 0.15 + 6 * (0.9333333333 - 5.0 / 6)) / 10));
  CHECK_THROWS_AS((void)lmp::calibration(std::vector<double>{1.5}, std::vector<bool>{true}), lmp::Error);
}

TEST_CASE("precision and recall at a threshold, counted by hand") {
  const std::vector<double> scores{0.99, 0.99, 0.97, 0.5, 0.1};
  const std::vector<bool> labels{true, false, true, true, false};
  const auto r = lmp::precision_recall(scores, labels, 0.98);
  CHECK(r.true_positives == 1);
  CHECK(r.false_positives == 1);
  CHECK(r.false_negatives == 2);
  CHECK(r.precision == doctest::Approx(0.5));
  CHECK(r.recall == doctest::Approx(1.0 / 3));
}

TEST_CASE("binned regression: counts, means and standard deviations per bin of prediction, by hand") {
  // Bin width 1: predictions 0.2, 0.7 -> [0, 1); 1.5 -> [1, 2); none in [2, 3); 3.9 -> [3, 4);
  // a negative prediction joins the first bin.
  const std::vector<double> predicted{0.2, 0.7, 1.5, 3.9, -0.5};
  const std::vector<double> truth{1.0, 3.0, 2.0, 4.0, 2.0};
  const auto table = lmp::binned_regression(predicted, truth, 1.0);
  REQUIRE(table.size() == 4);
  CHECK(table[0].count == 3);
  CHECK(table[0].mean_true == doctest::Approx(2.0));
  CHECK(table[0].sd_true == doctest::Approx(std::sqrt(2.0 / 3.0)));  // population sd of 1, 3, 2
  CHECK(table[0].mean_predicted == doctest::Approx(0.4 / 3));
  CHECK(table[1].count == 1);
  CHECK(table[1].sd_true == 0.0);
  CHECK(table[2].count == 0);
  CHECK(table[3].lower == 3.0);
  CHECK(table[3].upper == 4.0);
  CHECK(table[3].mean_true == 4.0);
  CHECK_THROWS_AS(lmp::binned_regression({1.0}, {}, 1.0), lmp::Error);
  CHECK_THROWS_AS(lmp::binned_regression({1.0}, {1.0}, 0.0), lmp::Error);
  CHECK_THROWS_AS(lmp::binned_regression({std::nan("")}, {1.0}, 1.0), lmp::Error);
}
