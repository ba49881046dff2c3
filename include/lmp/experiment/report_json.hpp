// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/eval/metrics.hpp>
#include <lmp/sim/execution.hpp>

namespace lmp::experiment {

/// A calibration table as JSON (lmp eval, the experiments).
inline nlohmann::json calibration_json(const std::vector<CalibrationBin>& table) {
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& b : table) {
    bins.push_back({{"lower", b.lower}, {"upper", b.upper}, {"count", b.count}, {"mean_predicted", b.mean_predicted},
                    {"observed", b.observed}});
  }
  return bins;
}

/// A binned regression as JSON.
inline nlohmann::json regression_json(const std::vector<RegressionBin>& table) {
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& b : table) {
    bins.push_back({{"lower", b.lower}, {"upper", b.upper}, {"count", b.count}, {"mean_predicted", b.mean_predicted},
                    {"mean_true", b.mean_true}, {"sd_true", b.sd_true}});
  }
  return bins;
}

/// One execution of a plan as JSON: its success, duration and motions, each failure named from
/// `failure_names` (the setup's). \throws lmp::Error for a failure number without a name.
template <class Names>
nlohmann::json run_json(const sim::PlanRun& run, const Names& failure_names) {
  nlohmann::json segments = nlohmann::json::array();
  for (const auto& s : run.segments) {
    if (s.failure < 0 || std::size_t(s.failure) >= std::size(failure_names)) {
      throw Error("experiment: failure " + std::to_string(s.failure) + " has no name among the setup's " +
                  std::to_string(std::size(failure_names)));
    }
    segments.push_back({{"success", s.success},
                        {"failure", std::string(failure_names[std::size_t(s.failure)])},
                        {"duration", s.duration},
                        {"end", {s.end.x, s.end.y, s.end.theta}}});
  }
  return {{"success", run.success()}, {"duration", run.duration()}, {"segments", segments}};
}

}  // namespace lmp::experiment
