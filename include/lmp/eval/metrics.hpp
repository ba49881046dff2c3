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

/// One bin of a calibration table: predictions in [lower, upper).
struct CalibrationBin {
  double lower = 0, upper = 0;
  std::size_t count = 0;
  double mean_predicted = 0;  ///< mean score in the bin
  double observed = 0;        ///< share of positive labels in the bin
};

/// Calibration in `bins` equal-width bins of the predicted probability (the last bin includes 1).
/// \throws lmp::Error for mismatched lengths, a score outside [0, 1] or zero bins.
template <class Scores, class Labels>
std::vector<CalibrationBin> calibration(const Scores& scores, const Labels& labels, std::size_t bins = 20) {
  if (std::size(scores) != std::size(labels)) throw Error("calibration: scores and labels differ in length");
  if (bins == 0) throw Error("calibration: needs at least one bin");
  std::vector<CalibrationBin> table(bins);
  for (std::size_t b = 0; b < bins; ++b) table[b].lower = double(b) / double(bins), table[b].upper = double(b + 1) / double(bins);
  for (std::size_t i = 0; i < std::size(scores); ++i) {
    const double p = scores[i];
    if (!(p >= 0 && p <= 1)) throw Error("calibration: a score lies outside [0, 1]");
    auto& bin = table[std::min(bins - 1, std::size_t(p * double(bins)))];
    ++bin.count;
    bin.mean_predicted += p;
    bin.observed += labels[i] ? 1.0 : 0.0;
  }
  for (auto& bin : table) {
    if (bin.count) bin.mean_predicted /= double(bin.count), bin.observed /= double(bin.count);
  }
  return table;
}

/// The expected calibration error: the count-weighted mean of |observed - mean predicted|.
inline double expected_calibration_error(const std::vector<CalibrationBin>& table) {
  double sum = 0;
  std::size_t total = 0;
  for (const auto& bin : table) sum += double(bin.count) * std::abs(bin.observed - bin.mean_predicted), total += bin.count;
  return total ? sum / double(total) : 0.0;
}

/// Precision and recall of "score > tau" as the prediction of a positive label.
struct PrecisionRecall {
  double precision = 0, recall = 0;
  std::size_t true_positives = 0, false_positives = 0, false_negatives = 0;
};

template <class Scores, class Labels>
PrecisionRecall precision_recall(const Scores& scores, const Labels& labels, double tau) {
  if (std::size(scores) != std::size(labels)) throw Error("precision_recall: scores and labels differ in length");
  PrecisionRecall r;
  for (std::size_t i = 0; i < std::size(scores); ++i) {
    const bool predicted = scores[i] > tau, actual = labels[i];
    r.true_positives += predicted && actual;
    r.false_positives += predicted && !actual;
    r.false_negatives += !predicted && actual;
  }
  const auto tp = double(r.true_positives);
  r.precision = r.true_positives + r.false_positives ? tp / double(r.true_positives + r.false_positives) : 1.0;
  r.recall = r.true_positives + r.false_negatives ? tp / double(r.true_positives + r.false_negatives) : 1.0;
  return r;
}

/// One bin of a regression table: predictions in [lower, upper), with the mean and standard
/// deviation of the true values there (the paper's duration plots).
struct RegressionBin {
  double lower = 0, upper = 0;
  std::size_t count = 0;
  double mean_predicted = 0, mean_true = 0, sd_true = 0;
};

/// The true values binned by prediction in bins of `width` from 0 (negative predictions fall in
/// the first bin), up to the bin of the largest prediction. 	hrows lmp::Error for mismatched
/// lengths, a non-finite value or a non-positive width.
inline std::vector<RegressionBin> binned_regression(const std::vector<double>& predicted, const std::vector<double>& truth,
                                                    double width) {
  if (predicted.size() != truth.size()) throw Error("binned_regression: predictions and truths differ in length");
  if (!(width > 0) || !std::isfinite(width)) throw Error("binned_regression: the bin width must be positive");
  double top = 0;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    if (!std::isfinite(predicted[i]) || !std::isfinite(truth[i])) throw Error("binned_regression: a value is not finite");
    top = std::max(top, predicted[i]);
  }
  std::vector<RegressionBin> table(std::size_t(top / width) + 1);
  std::vector<double> squares(table.size());
  for (std::size_t b = 0; b < table.size(); ++b) table[b].lower = double(b) * width, table[b].upper = double(b + 1) * width;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    const auto b = std::min(table.size() - 1, std::size_t(std::max(0.0, predicted[i]) / width));
    ++table[b].count;
    table[b].mean_predicted += predicted[i];
    table[b].mean_true += truth[i];
    squares[b] += truth[i] * truth[i];
  }
  for (std::size_t b = 0; b < table.size(); ++b) {
    auto& bin = table[b];
    if (!bin.count) continue;
    const double n = double(bin.count);
    bin.mean_predicted /= n;
    bin.mean_true /= n;
    bin.sd_true = std::sqrt(std::max(0.0, squares[b] / n - bin.mean_true * bin.mean_true));
  }
  return table;
}

}  // namespace lmp
