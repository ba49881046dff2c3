// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>

#include <lmp/error.hpp>
#include <lmp/experiment/paths.hpp>

namespace lmp::experiment {

/// The two-sided exact sign test (McNemar's exact test): the probability, were each of the
/// `a + b` outcomes a fair coin, of a split at least as uneven as `a` against `b`.
inline double sign_test_p(std::size_t a, std::size_t b) {
  const std::size_t n = a + b, k = std::min(a, b);
  if (2 * k == n) return 1;
  // P(X <= k) for X ~ Binomial(n, 1/2), term by term in logs: n may be large.
  const double log_n_factorial_over_2n = std::lgamma(double(n) + 1) - double(n) * std::log(2.0);
  double tail = 0;
  for (std::size_t i = 0; i <= k; ++i) {
    tail += std::exp(log_n_factorial_over_2n - std::lgamma(double(i) + 1) - std::lgamma(double(n - i) + 1));
  }
  return std::min(1.0, 2 * tail);
}

/// Two models' executed success over the pairs both solve, trial k of each on the same pair:
/// the rover issue's "ahead on executed success", and how far chance explains the difference.
struct PairedSuccess {
  std::size_t pairs = 0;                                ///< solved by both
  std::size_t first_succeeded = 0, second_succeeded = 0;  ///< of those, the runs that succeeded
  std::size_t only_first = 0, only_second = 0;            ///< pairs where one model's run alone succeeded
  double sign_test_p = 1;                               ///< of only_first against only_second
};

/// \throws lmp::Error unless both models have a trial for every pair.
inline PairedSuccess paired_success(std::span<const PathTrial> first, std::span<const PathTrial> second) {
  if (first.size() != second.size()) {
    throw Error("experiment: " + std::to_string(first.size()) + " trials of one model against " +
                std::to_string(second.size()) + " of the other: they must be on the same pairs");
  }
  PairedSuccess s;
  for (std::size_t k = 0; k < first.size(); ++k) {
    if (!first[k].solved || !second[k].solved) continue;
    const bool a = first[k].run.success(), b = second[k].run.success();
    ++s.pairs;
    s.first_succeeded += a, s.second_succeeded += b;
    s.only_first += a && !b, s.only_second += b && !a;
  }
  s.sign_test_p = experiment::sign_test_p(s.only_first, s.only_second);
  return s;
}

}  // namespace lmp::experiment
