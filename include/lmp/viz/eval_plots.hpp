// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <lmp/eval/metrics.hpp>
#include <lmp/viz/plot.hpp>

namespace lmp {

namespace detail {
inline std::string with_digits(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}
}  // namespace detail

/// The ROC curve of success scores against labels, with its AUC in the title.
inline Image roc_picture(const std::vector<double>& scores, const std::vector<bool>& labels) {
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  const double positives = double(std::count(labels.begin(), labels.end(), true));
  const double negatives = double(labels.size()) - positives;
  Chart chart(520, 520, 0, 1, 0, 1);
  chart.axes("ROC  AUC " + detail::with_digits(roc_auc(scores, labels), 3), "FALSE POSITIVE RATE", "TRUE POSITIVE RATE", 0.2,
             0.2);
  chart.line(0, 0, 1, 1, {0.6, 0.6, 0.6}, 1);
  double tp = 0, fp = 0, last_x = 0, last_y = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    (labels[order[i]] ? tp : fp) += 1;
    if (i + 1 < order.size() && scores[order[i + 1]] == scores[order[i]]) continue;  // ties: one step
    const double x = fp / negatives, y = tp / positives;
    chart.line(last_x, last_y, x, y, {0.1, 0.3, 0.8}, 2.5);
    last_x = x, last_y = y;
  }
  return chart.image();
}

/// Predicted against observed success per calibration bin (dots sized by count, the diagonal
/// is perfect calibration), with the bins' counts of `counted` (motions, sub-paths) as bars
/// along the bottom.
inline Image calibration_picture(const std::vector<CalibrationBin>& table, const std::string& counted = "MOTIONS") {
  Chart chart(520, 520, 0, 1, 0, 1);
  chart.axes("CALIBRATION  ECE " + detail::with_digits(expected_calibration_error(table), 3), "PREDICTED SUCCESS",
             "OBSERVED", 0.2, 0.2);
  chart.line(0, 0, 1, 1, {0.6, 0.6, 0.6}, 1);
  std::size_t most = 1;
  for (const auto& b : table) most = std::max(most, b.count);
  for (const auto& b : table) {
    if (!b.count) continue;
    // Counts on a log scale, up to a fifth of the height.
    const double h = 0.2 * std::log1p(double(b.count)) / std::log1p(double(most));
    chart.bar(b.lower + 0.005, 0, b.upper - 0.005, h, {0.75, 0.75, 0.85});
  }
  for (const auto& b : table) {
    if (b.count) chart.point(b.mean_predicted, b.observed, 2.5 + 3 * std::log10(double(b.count)) / 2, {0.85, 0.3, 0.1});
  }
  chart.text(chart.px(0.02), chart.py(0.23), "BARS: " + counted + " PER BIN (LOG)", {0.3, 0.3, 0.5});
  return chart.image();
}

/// Predicted against true regression values (a sample of points), with the mean +- standard
/// deviation of the truth per bin of prediction of width `bin`.
inline Image regression_picture(const std::vector<double>& predicted, const std::vector<double>& truth, double bin,
                                const std::string& name) {
  double hi = 0;
  for (std::size_t i = 0; i < predicted.size(); ++i) hi = std::max({hi, predicted[i], truth[i]});
  hi = hi > 0 ? hi * 1.05 : 1;
  const double tick = std::pow(10, std::floor(std::log10(hi / 2)));
  Chart chart(520, 520, 0, hi, 0, hi);
  chart.axes(name, "PREDICTED", "TRUE", tick, tick);
  chart.line(0, 0, hi, hi, {0.6, 0.6, 0.6}, 1);
  const std::size_t stride = std::max<std::size_t>(1, predicted.size() / 3000);
  for (std::size_t i = 0; i < predicted.size(); i += stride) chart.point(predicted[i], truth[i], 1.5, {0.1, 0.3, 0.8}, 0.3);
  for (const auto& b : binned_regression(predicted, truth, bin)) {
    if (b.count < 5) continue;
    const double centre = 0.5 * (b.lower + b.upper);
    chart.line(centre, b.mean_true - b.sd_true, centre, b.mean_true + b.sd_true, {0.85, 0.3, 0.1}, 2);
    chart.point(centre, b.mean_true, 4, {0.85, 0.3, 0.1});
  }
  return chart.image();
}

}  // namespace lmp
