// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/eval/metrics.hpp>
#include <lmp/eval/subpaths.hpp>
#include <lmp/experiment/report_json.hpp>
#include <lmp/sim/execution.hpp>
#include <lmp/terrain/heightmap.hpp>
#include <lmp/viz/eval_plots.hpp>
#include <lmp/viz/hillshade.hpp>
#include <lmp/viz/plan_picture.hpp>

namespace lmp::experiment {

/// One model's path for one start/goal pair, and its execution (Guzzi et al. 2020, Sec. V-A).
struct PathTrial {
  bool solved = false;
  std::vector<Eigen::Vector2d> path;  ///< the plan's positions, for pictures
  std::vector<double> predicted_success, predicted_duration;  ///< per motion
  sim::PlanRun run;
};

/// The trial's predicted path success: the product of its motions' (1 for an empty plan).
inline double predicted_path_success(const PathTrial& t) {
  double p = 1;
  for (const double e : t.predicted_success) p *= e;
  return p;
}

/// The position of a state, for pictures: the state itself for points of the plane, else its
/// position().
template <class State>
Eigen::Vector2d planar_position(const State& q) {
  if constexpr (requires { q.position(); }) {
    return q.position();
  } else {
    return Eigen::Vector2d(q);
  }
}

/// The trial of `plan`: its positions and predictions and, if it is solved, `run(plan)` (a
/// sim::PlanRun: the plan executed in a simulator or on the robot).
template <class PlanT, class Run>
PathTrial path_trial(const PlanT& plan, Run run) {
  PathTrial t;
  t.solved = plan.solved;
  if (!plan.solved) return t;
  for (const auto& q : plan.states) t.path.push_back(planar_position(q));
  for (const auto& e : plan.estimates) t.predicted_success.push_back(e.success), t.predicted_duration.push_back(e.duration);
  t.run = run(plan);
  return t;
}

/// Counts and AUC of one row of Table I.
struct TableRow {
  std::size_t count = 0, successes = 0;
  std::optional<double> auc;  ///< none when every outcome is the same
};

/// The motions run at one place in their paths: how many, how many failed, their mean
/// predicted success (to tell failures at a risky start or goal from those on the way).
struct PlaceRow {
  std::size_t count = 0, failures = 0;
  double mean_predicted = 0;
};

/// What the path experiment measures over a model's trials: Table I (single motions, paths and
/// sub-paths), the executed success rate against the mean predicted one, the motions by their
/// place in the path, and the sub-path calibration and durations.
struct PathReport {
  std::size_t trials = 0, solved = 0, succeeded = 0;
  double mean_predicted_path_success = 0;  ///< over the solved trials
  /// The first motion of each path, the last (of paths of two or more), those in between.
  PlaceRow first_motions, middle_motions, last_motions;
  double mean_duration_of_successful_paths = 0;
  TableRow motions, paths, sub_paths;
  std::vector<CalibrationBin> sub_path_calibration;  ///< 20 bins
  double sub_path_ece = 0;
  double sub_path_worst_gap = 0;  ///< |observed - predicted| in bins of >= 50 sub-paths
  std::vector<RegressionBin> sub_path_durations;  ///< 3 s bins of the successful sub-paths
  std::vector<double> path_predicted;  ///< per solved trial: the product of its p
  // The sub-paths' predictions and outcomes, for pictures.
  std::vector<double> sub_predicted_duration, sub_duration;

  [[nodiscard]] double executed_success_rate() const { return solved ? double(succeeded) / double(solved) : 0.0; }
};

namespace detail {
inline TableRow table_row(const std::vector<double>& p, const std::vector<bool>& ok) {
  TableRow row{ok.size(), std::size_t(std::count(ok.begin(), ok.end(), true)), std::nullopt};
  if (row.successes > 0 && row.successes < row.count) row.auc = roc_auc(p, ok);
  return row;
}
}  // namespace detail

/// The path experiment's analysis of `trials` (the paper's code: every sub-path that starts at
/// the start or after a motion that succeeded).
/// \throws lmp::Error if a trial ran more motions than it planned or lacks predictions.
inline PathReport analyse(const std::vector<PathTrial>& trials) {
  PathReport r;
  r.trials = trials.size();
  std::vector<double> motion_p, sub_p;
  std::vector<bool> motion_ok, path_ok, sub_ok;
  double executed_time = 0;
  for (const auto& t : trials) {
    if (!t.solved) continue;
    if (t.run.segments.size() > t.predicted_success.size() || t.predicted_duration.size() != t.predicted_success.size()) {
      throw Error("experiment: a trial ran " + std::to_string(t.run.segments.size()) + " motions of a path with " +
                  std::to_string(t.predicted_success.size()) + " predicted ones");
    }
    ++r.solved;
    r.succeeded += t.run.success();
    if (t.run.success()) executed_time += t.run.duration();
    r.path_predicted.push_back(predicted_path_success(t));
    path_ok.push_back(t.run.success());
    std::vector<bool> ran_ok;
    std::vector<double> ran_duration;
    for (std::size_t k = 0; k < t.run.segments.size(); ++k) {
      PlaceRow& place = k == 0 ? r.first_motions : k + 1 == t.predicted_success.size() ? r.last_motions : r.middle_motions;
      ++place.count;
      place.failures += !t.run.segments[k].success;
      place.mean_predicted += t.predicted_success[k];  // a sum until the end
      motion_p.push_back(t.predicted_success[k]);
      motion_ok.push_back(t.run.segments[k].success);
      ran_ok.push_back(t.run.segments[k].success);
      ran_duration.push_back(t.run.segments[k].duration);
    }
    for (const auto& s : sub_paths(t.predicted_success, t.predicted_duration, ran_ok, ran_duration)) {
      sub_p.push_back(s.predicted_success);
      sub_ok.push_back(s.success);
      if (s.success) r.sub_predicted_duration.push_back(s.predicted_duration), r.sub_duration.push_back(s.duration);
    }
  }
  r.mean_duration_of_successful_paths = r.succeeded ? executed_time / double(r.succeeded) : 0.0;
  for (const double p : r.path_predicted) r.mean_predicted_path_success += p / double(r.solved);
  for (PlaceRow* place : {&r.first_motions, &r.middle_motions, &r.last_motions}) {
    if (place->count > 0) place->mean_predicted /= double(place->count);
  }
  r.motions = detail::table_row(motion_p, motion_ok);
  r.paths = detail::table_row(r.path_predicted, path_ok);
  r.sub_paths = detail::table_row(sub_p, sub_ok);
  r.sub_path_calibration = calibration(sub_p, sub_ok, 20);
  r.sub_path_ece = expected_calibration_error(r.sub_path_calibration);
  for (const auto& b : r.sub_path_calibration) {
    if (b.count >= 50) r.sub_path_worst_gap = std::max(r.sub_path_worst_gap, std::abs(b.observed - b.mean_predicted));
  }
  r.sub_path_durations = binned_regression(r.sub_predicted_duration, r.sub_duration, 3.0);
  return r;
}

/// The report as JSON, with every trial (its path, prediction and run; failures named from
/// `failure_names`).
template <class Names>
nlohmann::json report_json(const PathReport& r, const std::vector<PathTrial>& trials, const Names& failure_names) {
  const auto row = [](const TableRow& t) {
    return nlohmann::json{{"count", t.count}, {"successes", t.successes},
                          {"auc", t.auc ? nlohmann::json(*t.auc) : nlohmann::json(nullptr)}};
  };
  const auto mean = [](double m, std::size_t count) { return count ? nlohmann::json(m) : nlohmann::json(nullptr); };
  const auto place = [&](const PlaceRow& p) {
    return nlohmann::json{{"count", p.count}, {"failures", p.failures}, {"mean_predicted_success", mean(p.mean_predicted, p.count)}};
  };
  nlohmann::json paths = nlohmann::json::array();
  for (const auto& t : trials) {
    nlohmann::json j{{"solved", t.solved}};
    if (t.solved) {
      nlohmann::json path = nlohmann::json::array();
      for (const auto& q : t.path) path.push_back({q.x(), q.y()});
      j["path"] = path;
      j["predicted_success"] = predicted_path_success(t);
      j["run"] = run_json(t.run, failure_names);
    }
    paths.push_back(j);
  }
  return {{"solved", r.solved},
          {"executed_success_rate", r.executed_success_rate()},
          {"mean_predicted_path_success", mean(r.mean_predicted_path_success, r.solved)},
          {"motions_by_place",
           {{"first", place(r.first_motions)}, {"middle", place(r.middle_motions)}, {"last", place(r.last_motions)}}},
          {"mean_duration_of_successful_paths", r.mean_duration_of_successful_paths},
          {"table_1", {{"motions", row(r.motions)}, {"paths", row(r.paths)}, {"sub_paths", row(r.sub_paths)}}},
          {"sub_path_calibration", calibration_json(r.sub_path_calibration)},
          {"sub_path_ece", r.sub_path_ece},
          {"sub_path_worst_gap_in_bins_of_50", r.sub_path_worst_gap},
          {"sub_path_durations", regression_json(r.sub_path_durations)},
          {"paths", paths}};
}

/// The pictures of a report: the sub-path calibration, the sub-path durations (none without a
/// successful sub-path) and every path over the map, green where its run succeeded, red where not.
struct PathPictures {
  Image calibration;
  std::optional<Image> durations;
  Image paths;
};

inline PathPictures path_pictures(const PathReport& r, const std::vector<PathTrial>& trials, const Heightmap& map) {
  PathPictures out{calibration_picture(r.sub_path_calibration, "SUB-PATHS"), std::nullopt, {}};
  if (!r.sub_duration.empty()) {
    out.durations = regression_picture(r.sub_predicted_duration, r.sub_duration, 3.0, "SUB-PATH DURATION (S)");
  }
  MapCanvas canvas(map, hillshade(map));
  for (const auto& t : trials) {
    for (std::size_t k = 0; k + 1 < t.path.size(); ++k) {
      canvas.line(t.path[k], t.path[k + 1], probability_colour(t.run.success() ? 1 : 0), 2, 0.8);
    }
  }
  out.paths = canvas.image();
  return out;
}

}  // namespace lmp::experiment
