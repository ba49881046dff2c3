// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <iterator>
#include <vector>

#include <lmp/error.hpp>

namespace lmp {

/// Area under the ROC curve of scores for binary labels (true = positive): the probability
/// that a random positive scores above a random negative, ties counting one half
/// (Mann-Whitney U / (n_pos n_neg)). \throws lmp::Error without both classes or for a NaN score.
/// Scores and labels are random-access ranges (e.g. std::vector<double>, std::vector<bool>).
template <class Scores, class Labels>
double roc_auc(const Scores& scores, const Labels& labels) {
  if (std::size(scores) != std::size(labels)) throw Error("roc_auc: scores and labels differ in length");
  std::vector<std::size_t> order(std::size(scores));
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (double s : scores) {
    if (std::isnan(s)) throw Error("roc_auc: a score is NaN");
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  double positive_rank_sum = 0;
  std::size_t positives = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) ++j;
    const double mid_rank = 0.5 * double(i + j + 1);  // ranks i+1 .. j, averaged over the tie
    for (std::size_t k = i; k < j; ++k) {
      if (labels[order[k]]) {
        positive_rank_sum += mid_rank;
        ++positives;
      }
    }
    i = j;
  }
  const std::size_t negatives = order.size() - positives;
  if (positives == 0 || negatives == 0) throw Error("roc_auc: needs both positive and negative labels");
  const double np = double(positives), nn = double(negatives);
  return (positive_rank_sum - np * (np + 1) / 2) / (np * nn);
}

}  // namespace lmp
