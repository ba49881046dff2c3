// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <vector>

#include <lmp/eval/subpaths.hpp>

TEST_CASE("sub-paths: every contiguous part from the start or after a success, counted by hand") {
  // Four planned motions; the third fails, so the fourth never runs.
  const std::vector<double> p{0.9, 0.8, 0.5, 0.7}, t{1, 2, 3, 4};
  const auto subs = lmp::sub_paths(p, t, {true, true, false}, {1.5, 2.5, 9.0});
  // Starts 0, 1, 2 (after successes), each running to the plan's end: 4 + 3 + 2 sub-paths.
  REQUIRE(subs.size() == 9);
  CHECK(subs[0].first == 0);
  CHECK(subs[0].last == 0);
  CHECK(subs[0].success);
  CHECK(subs[0].duration == 1.5);
  CHECK(subs[1].predicted_success == doctest::Approx(0.72));
  CHECK(subs[1].predicted_duration == 3.0);
  CHECK(subs[1].success);
  CHECK(subs[1].duration == 4.0);
  CHECK_FALSE(subs[2].success);  // [0, 2] holds the failure
  CHECK_FALSE(subs[3].success);  // [0, 3] reaches past it
  CHECK(subs[3].predicted_success == doctest::Approx(0.9 * 0.8 * 0.5 * 0.7));
  CHECK(subs[4].first == 1);
  CHECK(subs[4].success);
  CHECK(subs[7].first == 2);
  CHECK_FALSE(subs[7].success);
  CHECK(subs[8].first == 2);
  CHECK(subs[8].last == 3);
  int successes = 0;
  for (const auto& s : subs) successes += s.success;
  CHECK(successes == 3);  // [0,0], [0,1], [1,1]
}

TEST_CASE("sub-paths: a fully successful path, and inconsistent inputs") {
  const auto subs = lmp::sub_paths({0.5, 0.5}, {1, 1}, {true, true}, {1, 1});
  CHECK(subs.size() == 3);  // [0,0], [0,1], [1,1]
  for (const auto& s : subs) CHECK(s.success);
  CHECK_THROWS_AS(lmp::sub_paths({0.5}, {1, 1}, {true}, {1}), lmp::Error);
  CHECK_THROWS_AS(lmp::sub_paths({0.5, 0.5}, {1, 1}, {false, true}, {1, 1}), lmp::Error);
  CHECK_THROWS_AS(lmp::sub_paths({0.5}, {1}, {true, true}, {1, 1}), lmp::Error);
}
