// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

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
          {"rewires", s.rewires},
          {"rejected_rewires", s.rejected_rewires},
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

/// How a plan file names and writes the values of a state or a control: the names in order,
/// and a function giving as many values (e.g. x, y, theta of a Pose2; v, omega of a Twist).
template <class T>
struct PlanFields {
  std::vector<std::string> names;
  std::function<std::vector<double>(const T&)> values;
};

namespace detail {
template <class T>
nlohmann::json field_values(const PlanFields<T>& fields, const T& x) {
  const std::vector<double> v = fields.values(x);
  if (v.size() != fields.names.size()) {
    throw Error("plan_json: " + std::to_string(v.size()) + " values for " + std::to_string(fields.names.size()) + " fields");
  }
  return v;
}
}  // namespace detail

/// A plan as JSON: `setup` (the robot's name), `solved`, `state_fields` and `states` (each as
/// the fields' values), `edges` ([{"p_success", "duration", "cost"}, ...]),
/// `success_probability`, `expected_duration`, `cost` and `stats`.
template <class State>
nlohmann::json plan_json(std::string_view setup, const Plan<State>& plan,
                         const std::type_identity_t<PlanFields<State>>& state) {
  nlohmann::json states = nlohmann::json::array(), edges = nlohmann::json::array();
  for (const State& q : plan.states) states.push_back(detail::field_values(state, q));
  for (std::size_t i = 0; i < plan.estimates.size(); ++i) {
    edges.push_back({{"p_success", plan.estimates[i].success},
                     {"duration", plan.estimates[i].duration},
                     {"cost", json_number(plan.edge_costs[i])}});
  }
  return {{"setup", setup},
          {"solved", plan.solved},
          {"state_fields", state.names},
          {"states", states},
          {"edges", edges},
          {"success_probability", plan.solved ? json_number(plan.success_probability()) : nullptr},
          {"expected_duration", plan.solved ? json_number(plan.expected_duration()) : nullptr},
          {"cost", json_number(plan.cost)},
          {"stats", stats_json(plan.stats)}};
}

/// A control plan as JSON: as plan_json, with `control_fields`, and each edge also holds its
/// control's values under those names.
template <class State, class Control>
nlohmann::json plan_json(std::string_view setup, const ControlPlan<State, Control>& plan,
                         const std::type_identity_t<PlanFields<State>>& state,
                         const std::type_identity_t<PlanFields<Control>>& control) {
  nlohmann::json j = plan_json(setup, static_cast<const Plan<State>&>(plan), state);
  j["control_fields"] = control.names;
  for (std::size_t i = 0; i < plan.controls.size(); ++i) {
    const nlohmann::json values = detail::field_values(control, plan.controls[i]);
    for (std::size_t k = 0; k < control.names.size(); ++k) j["edges"][i][control.names[k]] = values[k];
  }
  return j;
}

/// A control plan written without its controls would lose them: give their fields.
template <class State, class Control>
nlohmann::json plan_json(std::string_view setup, const ControlPlan<State, Control>& plan,
                         const std::type_identity_t<PlanFields<State>>& state) = delete;

/// Pose2 as x, y, theta; Twist as v, omega.
inline PlanFields<Pose2<double>> pose_fields() {
  return {{"x", "y", "theta"}, [](const Pose2<double>& q) { return std::vector<double>{q.x, q.y, q.theta}; }};
}
inline PlanFields<Twist> twist_fields() {
  return {{"v", "omega"}, [](const Twist& u) { return std::vector<double>{u.v, u.omega}; }};
}

/// One edge of a plan file.
struct PlanFileEdge {
  double p_success = 0;
  double duration = 0;
  std::vector<double> control;  ///< the values of the plan's control_fields; none for target motions
};

/// What `lmp plan` writes and `lmp execute` reads: the setup, the states and the edges.
struct PlanFile {
  std::string setup;  ///< the robot's name
  bool solved = false;
  std::vector<std::string> state_fields;
  std::vector<std::vector<double>> states;
  std::vector<std::string> control_fields;  ///< empty for plans of target motions
  std::vector<PlanFileEdge> edges;
};

namespace detail {
/// A list of distinct, non-empty field names.
inline std::vector<std::string> field_names(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto& list = member(j, key, where);
  const auto bad = [&] { return Error(where + ": \"" + key + "\" must be a list of distinct names"); };
  if (!list.is_array() || list.size() > 64) throw bad();
  std::vector<std::string> names;
  for (const auto& n : list) {
    if (!n.is_string() || n.get<std::string>().empty()) throw bad();
    if (std::find(names.begin(), names.end(), n.get<std::string>()) != names.end()) throw bad();
    names.push_back(n.get<std::string>());
  }
  return names;
}
}  // namespace detail

/// Reads a plan file's text (`name` is used in messages). Checks every field that lmp execute
/// relies on: states hold one finite number per state field, one state more than edges; each
/// edge's p_success lies in [0, 1]; with control fields, every edge holds each of them.
/// \throws lmp::Error naming the file and the offending field.
inline PlanFile parse_plan_json(std::string_view text, const std::string& name) {
  const nlohmann::json j = lmp::detail::parse_json(text, name);
  PlanFile plan;
  const auto& setup = detail::member(j, "setup", name);
  if (!setup.is_string() || setup.get<std::string>().empty()) throw Error(name + ": \"setup\" must name the robot");
  plan.setup = setup.get<std::string>();
  const auto& solved = detail::member(j, "solved", name);
  if (!solved.is_boolean()) throw Error(name + ": \"solved\" must be true or false");
  plan.solved = solved.get<bool>();
  plan.state_fields = detail::field_names(j, "state_fields", name);
  if (plan.state_fields.empty()) throw Error(name + ": \"state_fields\" must name at least one field");
  if (j.contains("control_fields")) plan.control_fields = detail::field_names(j, "control_fields", name);
  for (const auto& f : plan.control_fields) {
    if (f == "p_success" || f == "duration" || f == "cost") throw Error(name + ": a control field cannot be named " + f);
  }
  const auto& states = detail::member(j, "states", name);
  const auto& edges = detail::member(j, "edges", name);
  if (!states.is_array() || !edges.is_array()) throw Error(name + ": \"states\" and \"edges\" must be arrays");
  std::string expected;
  for (const auto& f : plan.state_fields) expected += (expected.empty() ? "" : ", ") + f;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string where = name + ": states[" + std::to_string(i) + "]";
    const auto& s = states[i];
    if (!s.is_array() || s.size() != plan.state_fields.size()) throw Error(where + ": expected [" + expected + "]");
    std::vector<double> values;
    for (const auto& v : s) values.push_back(detail::finite_number(v, where));
    plan.states.push_back(std::move(values));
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
    for (const auto& f : plan.control_fields) {
      edge.control.push_back(detail::finite_number(detail::member(e, f.c_str(), where), where + "." + f));
    }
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
