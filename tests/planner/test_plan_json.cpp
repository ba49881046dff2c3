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
  nlohmann::json j = lmp::plan_json(plan, [](const lmp::Pose2<double>& p) { return p; });
  j["setup"] = "diffdrive";
  return j.dump();
}
}  // namespace

TEST_CASE("plan json: what the writer writes, the reader reads back") {
  const auto plan = two_edges();
  const nlohmann::json j = nlohmann::json::parse(text(plan));
  CHECK(j["success_probability"].get<double>() == doctest::Approx(0.99 * 0.985));
  CHECK(j["stats"].contains("iterations"));
  const lmp::PlanFile file = lmp::parse_plan_json(text(plan), "plan.json");
  CHECK(file.solved);
  CHECK(file.setup == "diffdrive");
  REQUIRE(file.states.size() == 3);
  CHECK(file.states[2] == plan.states[2]);
  REQUIRE(file.edges.size() == 2);
  CHECK(file.edges[1].p_success == 0.985);
  REQUIRE(file.edges[1].control.has_value());
  CHECK(*file.edges[1].control == plan.controls[1]);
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
  j = good, j["setup"] = "tank";
  rejects(j, "\"setup\" must be");
  j = good, j["solved"] = 1;
  rejects(j, "\"solved\" must be true or false");
  j = good, j["states"][1] = {1, 2};
  rejects(j, "states[1]: expected [x, y, theta]");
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
  j = good, j["edges"][0].erase("v"), j["edges"][0].erase("omega");
  rejects(j, "edges[0]: a diffdrive edge needs its control");
  // A number too large for a double is no valid JSON number.
  j = good, j["edges"][0]["v"] = 12345;
  std::string huge = j.dump();
  huge.replace(huge.find("12345"), 5, "1e400");
  CHECK_THROWS_WITH_AS((void)lmp::parse_plan_json(huge, "p.json"), doctest::Contains("number overflow"), lmp::Error);
}
