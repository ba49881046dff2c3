// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>
#include <type_traits>

#include <lmp/detail/file.hpp>
#include <lmp/detail/json.hpp>
#include <lmp/error.hpp>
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
          {"first_solution_seconds", json_number(s.first_solution_seconds)},
          {"cost_trace", [&] {
             nlohmann::json trace = nlohmann::json::array();
             for (const auto& p : s.cost_trace) trace.push_back({{"iteration", p.iteration}, {"seconds", p.seconds}, {"cost", p.cost}});
             return trace;
           }()}};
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

/// One edge of a plan file.
struct PlanFileEdge {
  double p_success = 0;
  double duration = 0;
  std::optional<Twist> control;  ///< the diffdrive's (v, omega); none for target motions
};

/// What `lmp plan` writes and `lmp execute` reads: the setup, the states and the edges.
struct PlanFile {
  std::string setup;  ///< "rover" or "diffdrive"
  bool solved = false;
  std::vector<Pose2<double>> states;
  std::vector<PlanFileEdge> edges;
};

namespace detail {
/// A required member of a JSON object. \throws lmp::Error naming the file and the key.
inline const nlohmann::json& member(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object()) throw Error(where + ": expected an object");
  const auto it = j.find(key);
  if (it == j.end()) throw Error(where + ": missing \"" + key + "\"");
  return *it;
}
inline double finite_number(const nlohmann::json& j, const std::string& where) {
  if (!j.is_number()) throw Error(where + ": expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw Error(where + ": not finite");
  return v;
}
}  // namespace detail

/// Reads a plan file's text (`name` is used in messages). Checks every field that lmp execute
/// relies on: states are [x, y, theta] of finite numbers, one more than the edges; each edge's
/// p_success lies in [0, 1]; controls, if any, are on every edge of a diffdrive plan.
/// \throws lmp::Error naming the file and the offending field.
inline PlanFile parse_plan_json(std::string_view text, const std::string& name) {
  const nlohmann::json j = lmp::detail::parse_json(text, name);
  PlanFile plan;
  const auto& setup = detail::member(j, "setup", name);
  if (!setup.is_string() || (setup != "rover" && setup != "diffdrive")) {
    throw Error(name + ": \"setup\" must be \"rover\" or \"diffdrive\"");
  }
  plan.setup = setup.get<std::string>();
  const auto& solved = detail::member(j, "solved", name);
  if (!solved.is_boolean()) throw Error(name + ": \"solved\" must be true or false");
  plan.solved = solved.get<bool>();
  const auto& states = detail::member(j, "states", name);
  const auto& edges = detail::member(j, "edges", name);
  if (!states.is_array() || !edges.is_array()) throw Error(name + ": \"states\" and \"edges\" must be arrays");
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string where = name + ": states[" + std::to_string(i) + "]";
    const auto& s = states[i];
    if (!s.is_array() || s.size() != 3) throw Error(where + ": expected [x, y, theta]");
    plan.states.push_back({detail::finite_number(s[0], where), detail::finite_number(s[1], where),
                           detail::finite_number(s[2], where)});
  }
  if (!edges.empty() && states.size() != edges.size() + 1) {
    throw Error(name + ": " + std::to_string(states.size()) + " states for " + std::to_string(edges.size()) +
                " edges; expected one state more than edges");
  }
  if (plan.solved && states.empty()) throw Error(name + ": a solved plan needs at least its start state");
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::string where = name + ": edges[" + std::to_string(i) + "]";
    const auto& e = edges[i];
    PlanFileEdge edge;
    edge.p_success = detail::finite_number(detail::member(e, "p_success", where), where + ".p_success");
    if (edge.p_success < 0 || edge.p_success > 1) throw Error(where + ".p_success: must lie in [0, 1]");
    edge.duration = detail::finite_number(detail::member(e, "duration", where), where + ".duration");
    if (e.contains("v") || e.contains("omega")) {
      edge.control = Twist{detail::finite_number(detail::member(e, "v", where), where + ".v"),
                           detail::finite_number(detail::member(e, "omega", where), where + ".omega")};
    }
    if (plan.setup == "diffdrive" && !edge.control) throw Error(where + ": a diffdrive edge needs its control v, omega");
    plan.edges.push_back(edge);
  }
  return plan;
}

/// Reads a plan file. \throws lmp::Error naming the file and the problem.
inline PlanFile read_plan_json(const std::filesystem::path& path) {
  const auto bytes = detail::read_file(path);
  return parse_plan_json({reinterpret_cast<const char*>(bytes.data()), bytes.size()}, path.string());
}

/// Writes JSON to a temporary file, then renames it: an existing file is never left half-written.
inline void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  detail::write_file_atomically(path, j.dump(1) + "\n");
}

}  // namespace lmp
