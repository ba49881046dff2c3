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
