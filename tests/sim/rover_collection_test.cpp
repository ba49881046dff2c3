// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// The SE(2) rover's data: terrains split so that every split holds every family, and motions
// that record where they ended and chain from there.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <lmp/robots/rover_collection.hpp>

TEST_CASE("rover-se2 terrains: every split holds every family, at the same mean height") {
  const auto terrains = lmp::rover_se2_terrains(88, 1);
  REQUIRE(terrains.size() == 88);
  // (family, split) -> terrains and their summed heights
  std::map<std::pair<lmp::TerrainFamily, lmp::data::Split>, std::pair<int, double>> seen;
  for (const auto& t : terrains) {
    CHECK(t.generator == "family");
    CHECK(t.family.size == 5.0);
    auto& [count, height] = seen[{t.family.family, t.split}];
    ++count, height += t.family.max_height;
  }
  CHECK(seen.size() == 11 * 3);
  for (const auto& entry : lmp::terrain_family_names) {
    const lmp::TerrainFamily family = entry.first;  // clang 14 cannot capture structured bindings
    const auto at = [&](lmp::data::Split s) { return seen.at({family, s}); };
    CHECK(at(lmp::data::Split::train).first == 5);
    CHECK(at(lmp::data::Split::validation).first == 1);
    CHECK(at(lmp::data::Split::evaluation).first == 2);
    const double train = at(lmp::data::Split::train).second / 5, evaluation = at(lmp::data::Split::evaluation).second / 2;
    CHECK(train == doctest::Approx(evaluation));
    CHECK(train == doctest::Approx(at(lmp::data::Split::validation).second));
  }
  // Different seeds, different terrains; too few rounds split by terrain.
  CHECK(lmp::rover_se2_terrains(88, 2)[0].family.seed != terrains[0].family.seed);
  CHECK_THROWS_WITH_AS(lmp::rover_se2_terrains(40, 1), doctest::Contains("multiple of 11"), lmp::Error);
  const auto few = lmp::rover_se2_terrains(12, 1);
  CHECK(std::count_if(few.begin(), few.end(), [](const auto& t) { return t.split == lmp::data::Split::evaluation; }) == 3);
}

TEST_CASE("rover-se2 collection: motions chain from where the last one ended, with the heading of travel") {
  lmp::data::Manifest m = lmp::data::Manifest::of<lmp::RoverSe2Setup>();
  m.end_pose = true, m.seed = 3, m.motions = 24, m.motions_per_chunk = 24;
  m.terrains = lmp::rover_se2_terrains(11, 3);
  const auto hills = std::find_if(m.terrains.begin(), m.terrains.end(),
                                  [](const auto& t) { return t.family.family == lmp::TerrainFamily::hills; });
  const std::size_t chunk = std::size_t(hills - m.terrains.begin());  // chunk c lies on terrain c
  m.motions = m.motions_per_chunk * (chunk + 1);
  const lmp::Heightmap map = hills->make();
  lmp::sim::RoverParameters p;
  p.steering = lmp::sim::RoverSteering::along_line;
  const auto records = lmp::RoverCollector{p}(map, m, chunk);
  REQUIRE(records.size() == 24);
  int chained = 0, successes = 0;
  std::vector<double> heading_errors;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    CHECK(r.terrain == chunk);
    const double c = std::cos(r.theta), s = std::sin(r.theta);
    const Eigen::Vector2d target(r.x + c * r.motion[0] - s * r.motion[1], r.y + s * r.motion[0] + c * r.motion[1]);
    const Eigen::Vector2d end(r.end_x, r.end_y);
    if (!r.success) continue;
    ++successes;
    CHECK((end - target).norm() <= 0.05 + 1e-9);
    heading_errors.push_back(std::abs(lmp::angle_difference(r.end_theta, std::atan2(target.y() - r.y, target.x() - r.x))));
    if (i + 1 < records.size() && records[i + 1].x == r.end_x && records[i + 1].y == r.end_y &&
        records[i + 1].theta == r.end_theta) {
      ++chained;
    }
  }
  CAPTURE(successes);
  CHECK(successes >= 18);  // hills are easy ground
  CHECK(chained >= successes / 2);  // chains of up to four: three of four successes continue
  std::nth_element(heading_errors.begin(), heading_errors.begin() + heading_errors.size() / 2, heading_errors.end());
  MESSAGE("median arrival heading off the line from start to target: ", heading_errors[heading_errors.size() / 2] * 180 / M_PI, " degrees");
  CHECK(heading_errors[heading_errors.size() / 2] < 10 * M_PI / 180);  // 17.5 when the line started after the turn
}
