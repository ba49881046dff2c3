// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>

#include <lmp/detail/file.hpp>
#include <lmp/planner/plan.hpp>
#include <lmp/space/se2.hpp>
#include <lmp/space/unicycle.hpp>

namespace lmp {

/// A number for JSON: non-finite values (an unsolved plan's cost) become null.
inline nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// The planner's statistics as a JSON object.
inline nlohmann::json stats_json(const PlannerStats& s) {
  return {{"iterations", s.iterations},
          {"tree_size", s.tree_size},
          {"features_calls", s.features_calls},
          {"estimate_calls", s.estimate_calls},
          {"rejected_infeasible", s.rejected_infeasible},
          {"rejected_out_of_range", s.rejected_out_of_range},
          {"pruned", s.pruned},
          {"seconds", s.seconds},
          {"first_solution_seconds", json_number(s.first_solution_seconds)}};
}

/// A plan as JSON: `solved`, `states` ([[x, y, theta], ...]; `pose(state)` gives each as a
/// Pose2), `edges` ([{"p_success", "duration", "cost"[, "v", "omega"]}, ...]),
/// `success_probability`, `expected_duration`, `cost` and `stats`.
template <class State, class PoseOf>
nlohmann::json plan_json(const Plan<State>& plan, PoseOf pose) {
  nlohmann::json states = nlohmann::json::array(), edges = nlohmann::json::array();
  for (const State& s : plan.states) {
    const Pose2<double> q = pose(s);
    states.push_back({q.x, q.y, q.theta});
  }
  for (std::size_t i = 0; i < plan.estimates.size(); ++i) {
    edges.push_back({{"p_success", plan.estimates[i].success},
                     {"duration", plan.estimates[i].duration},
                     {"cost", json_number(plan.edge_costs[i])}});
  }
  return {{"solved", plan.solved},
          {"states", states},
          {"edges", edges},
          {"success_probability", plan.solved ? json_number(plan.success_probability()) : nullptr},
          {"expected_duration", plan.solved ? json_number(plan.expected_duration()) : nullptr},
          {"cost", json_number(plan.cost)},
          {"stats", stats_json(plan.stats)}};
}

/// A control plan as JSON: as plan_json, and each edge also holds its control (v, omega).
template <class PoseOf>
nlohmann::json plan_json(const ControlPlan<Pose2<double>, Twist>& plan, PoseOf pose) {
  nlohmann::json j = plan_json(static_cast<const Plan<Pose2<double>>&>(plan), pose);
  for (std::size_t i = 0; i < plan.controls.size(); ++i) {
    j["edges"][i]["v"] = plan.controls[i].v;
    j["edges"][i]["omega"] = plan.controls[i].omega;
  }
  return j;
}

/// Writes JSON to a temporary file, then renames it: an existing file is never left half-written.
inline void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  detail::write_file_atomically(path, j.dump(1) + "\n");
}

}  // namespace lmp
