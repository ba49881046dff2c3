// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <string>

#include <lmp/planner/plan_json.hpp>

namespace {
lmp::ControlPlan<lmp::Pose2<double>, lmp::Twist> two_edges() {
  lmp::ControlPlan<lmp::Pose2<double>, lmp::Twist> plan;
  plan.solved = true;
  plan.states = {{0, 0, 0}, {0.08, 0, 0}, {0.15, 0.02, 0.5}};
  plan.controls = {{0.08, 0}, {0.08, 0.5}};
  plan.estimates = {{0.99, 0.08}, {0.985, 0.079}};
  plan.edge_costs = {1, 1};
  plan.cost = 2;
  return plan;
}
std::string text(const lmp::ControlPlan<lmp::Pose2<double>, lmp::Twist>& plan) {
  return lmp::plan_json("diffdrive", plan, lmp::pose_fields(), lmp::twist_fields()).dump();
}
}  // namespace

TEST_CASE("plan json: what the writer writes, the reader reads back") {
  const auto plan = two_edges();
  const nlohmann::json j = nlohmann::json::parse(text(plan));
  CHECK(j["setup"] == "diffdrive");
  CHECK(j["success_probability"].get<double>() == doctest::Approx(0.99 * 0.985));
  CHECK(j["stats"].contains("iterations"));
  const lmp::PlanFile file = lmp::parse_plan_json(text(plan), "plan.json");
  CHECK(file.solved);
  CHECK(file.setup == "diffdrive");
  CHECK(file.state_fields == std::vector<std::string>{"x", "y", "theta"});
  CHECK(file.control_fields == std::vector<std::string>{"v", "omega"});
  REQUIRE(file.states.size() == 3);
  CHECK(file.states[2] == std::vector<double>{0.15, 0.02, 0.5});
  REQUIRE(file.edges.size() == 2);
  CHECK(file.edges[1].p_success == 0.985);
  CHECK(file.edges[1].control == std::vector<double>{0.08, 0.5});
  CHECK(j["edges"][1]["omega"] == 0.5);  // controls by name, beside the estimates
}

namespace {
// A robot of lmp's users: a state and a control lmp has never seen.
struct Hop {
  double x, y, z;
};
struct Jump {
  double dx, dy, height, spin;
};
template <class PlanT, class Fields>
concept WritableWithStatesOnly = requires(const PlanT& plan, const Fields& fields) { lmp::plan_json("x", plan, fields); };
}  // namespace

TEST_CASE("plan json: any robot's states and controls round-trip through its own fields") {
  lmp::ControlPlan<Hop, Jump> plan;
  plan.solved = true;
  plan.states = {{0, 0, 0.1}, {0.3, 0.1, 0.2}};
  plan.controls = {{0.3, 0.1, 0.5, -1}};
  plan.estimates = {{0.9, 1.5}};
  plan.edge_costs = {0.1};
  plan.cost = 0.1;
  const lmp::PlanFields<Hop> hop{{"x", "y", "z"}, [](const Hop& h) { return std::vector<double>{h.x, h.y, h.z}; }};
  const lmp::PlanFields<Jump> jump{{"dx", "dy", "height", "spin"},
                                   [](const Jump& u) { return std::vector<double>{u.dx, u.dy, u.height, u.spin}; }};
  const auto file = lmp::parse_plan_json(lmp::plan_json("hopper", plan, hop, jump).dump(), "hop.json");
  CHECK(file.setup == "hopper");
  CHECK(file.state_fields == hop.names);
  CHECK(file.states[1] == std::vector<double>{0.3, 0.1, 0.2});
  CHECK(file.control_fields == jump.names);
  CHECK(file.edges[0].control == std::vector<double>{0.3, 0.1, 0.5, -1});
  // Fields that do not match the values are a programming error, reported, not written.
  const lmp::PlanFields<Hop> short_fields{{"x", "y"}, hop.values};
  CHECK_THROWS_WITH_AS((void)lmp::plan_json("hopper", plan, short_fields, jump), doctest::Contains("3 values for 2 fields"),
                       lmp::Error);
  // A control plan written without its controls' fields does not compile (it would lose them).
  static_assert(!WritableWithStatesOnly<lmp::ControlPlan<Hop, Jump>, lmp::PlanFields<Hop>>);
  static_assert(WritableWithStatesOnly<lmp::Plan<Hop>, lmp::PlanFields<Hop>>);
}

TEST_CASE("plan json: malformed files are rejected with a message naming the field") {
  const nlohmann::json good = nlohmann::json::parse(text(two_edges()));
  const auto rejects = [](const nlohmann::json& j, const std::string& fragment) {
    CAPTURE(fragment);
    CHECK_THROWS_WITH_AS((void)lmp::parse_plan_json(j.dump(), "p.json"), doctest::Contains(fragment.c_str()), lmp::Error);
  };
  CHECK_THROWS_WITH_AS((void)lmp::parse_plan_json("{\"setup\": ", "p.json"), doctest::Contains("p.json: not valid JSON"),
                       lmp::Error);
  CHECK_THROWS_WITH_AS((void)lmp::parse_plan_json("", "p.json"), doctest::Contains("not valid JSON"), lmp::Error);
  CHECK_THROWS_WITH_AS((void)lmp::parse_plan_json("[1, 2]", "p.json"), doctest::Contains("expected an object"), lmp::Error);
  auto j = good;
  j.erase("states");
  rejects(j, "missing \"states\"");
  j = good, j["setup"] = 7;
  rejects(j, "\"setup\" must name the robot");
  j = good, j.erase("state_fields");
  rejects(j, "missing \"state_fields\"");
  j = good, j["state_fields"] = {"x", "x", "theta"};
  rejects(j, "\"state_fields\" must be a list of distinct names");
  j = good, j["control_fields"] = {"v", "cost"};
  rejects(j, "a control field cannot be named cost");
  j = good, j["solved"] = 1;
  rejects(j, "\"solved\" must be true or false");
  j = good, j["states"][1] = {1, 2};
  rejects(j, "states[1]: expected [x, y, theta]");  // named by the file's state_fields
  j = good, j["states"][0][2] = "north";
  rejects(j, "states[0]: expected a number");
  j = good, j["states"].erase(2);
  rejects(j, "2 states for 2 edges");
  j = good, j["edges"][0]["p_success"] = 1.5;
  rejects(j, "edges[0].p_success: must lie in [0, 1]");
  j = good, j["edges"][1].erase("duration");
  rejects(j, "edges[1]: missing \"duration\"");
  j = good, j["edges"][1].erase("omega");
  rejects(j, "edges[1]: missing \"omega\"");
  // A number too large for a double is no valid JSON number.
  j = good, j["edges"][0]["v"] = 12345;
  std::string huge = j.dump();
  huge.replace(huge.find("12345"), 5, "1e400");
  CHECK_THROWS_WITH_AS((void)lmp::parse_plan_json(huge, "p.json"), doctest::Contains("number overflow"), lmp::Error);
}
