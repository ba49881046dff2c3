// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include <lmp/detail/json.hpp>
#include <lmp/error.hpp>
#include <lmp/experiment/paths.hpp>
#include <lmp/experiment/report_json.hpp>

namespace lmp::experiment {

/// One start/goal pair of the path experiment, finished: each model's trial by the model's name
/// ("cnn", "geometric"). Stored as JSON with everything analyse() reads, so that a report made
/// from stored pairs equals the report of the run that made them.
struct PairResult {
  Eigen::Vector2d start = Eigen::Vector2d::Zero(), goal = Eigen::Vector2d::Zero();
  std::map<std::string, PathTrial> trials;
};

/// A trial as JSON: report_json's form of a path plus the per-motion predictions.
template <class Names>
nlohmann::json trial_json(const PathTrial& t, const Names& failure_names) {
  nlohmann::json j{{"solved", t.solved}};
  if (!t.solved) return j;
  nlohmann::json path = nlohmann::json::array();
  for (const auto& q : t.path) path.push_back({q.x(), q.y()});
  j["path"] = path;
  j["predicted_success"] = t.predicted_success;
  j["predicted_duration"] = t.predicted_duration;
  j["run"] = run_json(t.run, failure_names);
  return j;
}

template <class Names>
nlohmann::json pair_result_json(const PairResult& r, const Names& failure_names) {
  nlohmann::json trials = nlohmann::json::object();
  for (const auto& [name, t] : r.trials) trials[name] = trial_json(t, failure_names);
  return {{"start", {r.start.x(), r.start.y()}}, {"goal", {r.goal.x(), r.goal.y()}}, {"trials", trials}};
}

namespace detail {
inline std::vector<double> finite_numbers(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array()) throw Error(where + ": expected a list of numbers");
  std::vector<double> v;
  for (std::size_t i = 0; i < j.size(); ++i) v.push_back(lmp::detail::finite_number(j[i], where + "[" + std::to_string(i) + "]"));
  return v;
}

// Bounds of what a trial may hold, so that what is read analyses and draws in bounded time and
// memory: positions within a kilometre, durations within a day.
inline constexpr double max_coordinate = 1e3, max_duration = 86400;

inline Eigen::Vector2d point(const nlohmann::json& j, const std::string& where) {
  const auto v = finite_numbers(j, where);
  if (v.size() != 2) throw Error(where + ": expected [x, y]");
  if (std::abs(v[0]) > max_coordinate || std::abs(v[1]) > max_coordinate) throw Error(where + ": beyond a kilometre");
  return {v[0], v[1]};
}

inline bool boolean(const nlohmann::json& j, const std::string& where) {
  if (!j.is_boolean()) throw Error(where + ": expected true or false");
  return j.get<bool>();
}

template <class Names>
sim::SegmentRun segment(const nlohmann::json& j, const Names& failure_names, const std::string& where) {
  using lmp::detail::member;
  sim::SegmentRun s;
  s.success = boolean(member(j, "success", where), where + ".success");
  const auto& failure = member(j, "failure", where);
  const auto names_begin = std::begin(failure_names), names_end = std::end(failure_names);
  const auto name = failure.is_string() ? std::find(names_begin, names_end, failure.template get<std::string>()) : names_end;
  if (name == names_end) throw Error(where + ".failure: not one of the setup's failure names");
  s.failure = int(std::distance(names_begin, name));
  if (s.success != (s.failure == 0)) throw Error(where + ": a motion succeeds exactly when its failure is the first name");
  s.duration = lmp::detail::finite_number(member(j, "duration", where), where + ".duration");
  if (s.duration < 0 || s.duration > max_duration) throw Error(where + ".duration: must lie in [0 s, a day]");
  const auto end = finite_numbers(member(j, "end", where), where + ".end");
  if (end.size() != 3) throw Error(where + ".end: expected [x, y, theta]");
  s.end = {end[0], end[1], end[2]};
  return s;
}
}  // namespace detail

/// Reads trial_json's form. \throws lmp::Error naming `where` and what is wrong.
template <class Names>
PathTrial parse_trial(const nlohmann::json& j, const Names& failure_names, const std::string& where) {
  using lmp::detail::member;
  PathTrial t;
  t.solved = detail::boolean(member(j, "solved", where), where + ".solved");
  if (!t.solved) return t;
  const auto& path = member(j, "path", where);
  if (!path.is_array()) throw Error(where + ".path: expected a list of [x, y]");
  for (std::size_t i = 0; i < path.size(); ++i) t.path.push_back(detail::point(path[i], where + ".path[" + std::to_string(i) + "]"));
  t.predicted_success = detail::finite_numbers(member(j, "predicted_success", where), where + ".predicted_success");
  t.predicted_duration = detail::finite_numbers(member(j, "predicted_duration", where), where + ".predicted_duration");
  if (t.path.size() != t.predicted_success.size() + 1 || t.predicted_duration.size() != t.predicted_success.size()) {
    throw Error(where + ": a path of n + 1 states needs n predicted successes and durations");
  }
  for (const double p : t.predicted_success) {
    if (p < 0 || p > 1) throw Error(where + ".predicted_success: must lie in [0, 1]");
  }
  for (const double d : t.predicted_duration) {
    if (d < 0 || d > detail::max_duration) throw Error(where + ".predicted_duration: must lie in [0 s, a day]");
  }
  const std::string run_where = where + ".run";
  const auto& segments = member(member(j, "run", where), "segments", run_where);
  if (!segments.is_array()) throw Error(run_where + ".segments: expected a list");
  t.run.planned = t.predicted_success.size();
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const std::string at = run_where + ".segments[" + std::to_string(k) + "]";
    if (k >= t.run.planned) throw Error(at + ": more motions ran than were planned");
    if (k > 0 && !t.run.segments.back().success) throw Error(at + ": the robot went on after a failure");
    t.run.segments.push_back(detail::segment(segments[k], failure_names, at));
  }
  if (t.run.segments.size() < t.run.planned && (t.run.segments.empty() || t.run.segments.back().success)) {
    throw Error(run_where + ": the run stopped before the plan's end without a failure");
  }
  return t;
}

/// Reads pair_result_json's form. \throws lmp::Error naming `where` and what is wrong.
template <class Names>
PairResult parse_pair_result(std::string_view text, const Names& failure_names, const std::string& where) {
  using lmp::detail::member;
  const nlohmann::json j = lmp::detail::parse_json(text, where);
  PairResult r;
  r.start = detail::point(member(j, "start", where), where + ".start");
  r.goal = detail::point(member(j, "goal", where), where + ".goal");
  const auto& trials = member(j, "trials", where);
  if (!trials.is_object()) throw Error(where + ".trials: expected an object of trials by model");
  for (const auto& [name, t] : trials.items()) r.trials[name] = parse_trial(t, failure_names, where + ".trials." + name);
  return r;
}

}  // namespace lmp::experiment
