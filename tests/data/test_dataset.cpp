// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include <lmp/data/dataset.hpp>

#include "fixtures/temp_dir.hpp"

namespace {
lmp::data::Manifest small_manifest() {
  lmp::data::Manifest m;
  m.setup = "diffdrive", m.failure_reasons = {"none", "contact"}, m.seed = 3, m.motions = 5, m.motions_per_chunk = 2;
  const auto splits = lmp::data::split_terrains(3);
  for (std::size_t t = 0; t < 3; ++t) {
    lmp::data::TerrainRef ref{.generator = "obstacles", .split = splits[t]};
    ref.obstacles.seed = 10 + t;
    m.terrains.push_back(ref);
  }
  m.terrains[2].generator = "family";
  m.terrains[2].family = {.family = lmp::TerrainFamily::rails, .size = 4, .cells = 100, .max_height = 0.3, .seed = 4};
  return m;
}
}  // namespace

TEST_CASE("dataset: splits by terrain as the paper's 7/2/3 of 12 and 3/1/2 of 6") {
  using lmp::data::Split;
  const auto count = [](const std::vector<Split>& s, Split which) { return std::count(s.begin(), s.end(), which); };
  const auto twelve = lmp::data::split_terrains(12), six = lmp::data::split_terrains(6);
  CHECK(count(twelve, Split::train) == 7);
  CHECK(count(twelve, Split::validation) == 2);
  CHECK(count(twelve, Split::evaluation) == 3);
  CHECK(count(six, Split::train) == 3);
  CHECK(count(six, Split::validation) == 1);
  CHECK(count(six, Split::evaluation) == 2);
  CHECK_THROWS_AS((void)lmp::data::split_terrains(2), lmp::Error);
}

TEST_CASE("dataset: manifest and chunks round-trip; chunks cycle through terrains with their own seeds") {
  lmp::test::TempDir tmp;
  const auto m = small_manifest();
  const lmp::data::DatasetDirectory dir(tmp.path() / "d");
  dir.create_or_check(m);
  dir.create_or_check(m);  // the same dataset again: fine
  CHECK(m.chunks() == 3);
  CHECK(m.chunk_size(2) == 1);
  CHECK(m.chunk_terrain(4) == 1);
  CHECK(m.chunk_seed(0) != m.chunk_seed(1));
  const auto back = dir.read_manifest();
  CHECK(lmp::data::manifest_json(back) == lmp::data::manifest_json(m));
  CHECK(back.terrains[2].make().heights().isApprox(lmp::generate_terrain(m.terrains[2].family).heights()));
  std::vector<lmp::data::MotionRecord> chunk{{0, 1.5, 2.25, -0.5, {0.08, 0.25}, true, 0.08, 0, 0, 0, 0},
                                             {0, 1.0, 1.0, 3.0, {-0.08, -0.5}, false, 0.02, 1, 0, 0, 0}};
  for (std::size_t c = 0; c < 3; ++c) {
    if (c == 2) chunk.resize(1);
    for (auto& r : chunk) r.terrain = std::uint32_t(m.chunk_terrain(c));
    dir.write_chunk(m, c, chunk);
  }
  const auto d = lmp::data::read_dataset(tmp.path() / "d");
  REQUIRE(d.motions.size() == 5);
  CHECK(d.motions[1].failure == 1);
  CHECK(d.motions[1].motion[0] == doctest::Approx(-0.08));
  CHECK(d.motions[3].terrain == 1);
  // A different dataset cannot be written into the same directory.
  auto other = m;
  other.seed = 4;
  CHECK_THROWS_WITH_AS(dir.create_or_check(other), doctest::Contains("holds a different dataset"), lmp::Error);
  std::filesystem::remove(dir.chunk_path(1));
  CHECK_THROWS_WITH_AS((void)lmp::data::read_dataset(tmp.path() / "d"), doctest::Contains("chunk 1 of 3 is missing"),
                       lmp::Error);
}

TEST_CASE("dataset: end poses round-trip where the manifest keeps them; older datasets read without") {
  lmp::test::TempDir tmp;
  auto m = small_manifest();
  m.end_pose = true;
  const lmp::data::DatasetDirectory dir(tmp.path() / "d");
  dir.create_or_check(m);
  const auto back = dir.read_manifest();
  CHECK(back.end_pose);
  CHECK(back.motion_values == 2);
  CHECK(lmp::data::manifest_json(back)["columns"].back() == "end_theta");
  lmp::data::MotionRecord r{0, 1, 1, 0, {0.3, 0.1}, false, 0, 1, 1.25, 0.75, -2.5};
  dir.write_chunk(m, 0, {r, r});
  const auto records = dir.read_chunk(m, 0);
  CHECK(records[1].end_x == 1.25);
  CHECK(records[1].end_y == 0.75);
  CHECK(records[1].end_theta == -2.5);
  // The same chunk read by a manifest without end poses has the wrong width.
  CHECK_THROWS_WITH_AS((void)dir.read_chunk(small_manifest(), 0), doctest::Contains("expected 2 x 9"), lmp::Error);
  CHECK_FALSE(lmp::data::parse_manifest(lmp::data::manifest_json(small_manifest()).dump(), "old").end_pose);
  r.end_theta = NAN;
  CHECK_THROWS_WITH_AS(dir.write_chunk(m, 0, {r, r}), doctest::Contains("not a finite float"), lmp::Error);
}

TEST_CASE("dataset: a robot's motions of any size, its own failure reasons and meanings round-trip") {
  lmp::test::TempDir tmp;
  lmp::data::Manifest m{.setup = "hopper", .motion_values = 3, .motion_meaning = "dx, dy, jump height (m)",
                        .regression_meaning = "energy (J)", .failure_reasons = {"none", "fell", "slipped"}, .seed = 2,
                        .motions = 2, .motions_per_chunk = 2};
  m.terrains = small_manifest().terrains;
  const lmp::data::DatasetDirectory dir(tmp.path());
  dir.create_or_check(m);
  CHECK(lmp::data::manifest_json(dir.read_manifest())["columns"] ==
        nlohmann::json{"terrain", "x", "y", "theta", "motion0", "motion1", "motion2", "success", "regression", "failure"});
  dir.write_chunk(m, 0, {{0, 1, 2, 0.5, {0.1, -0.2, 0.3}, false, 1.5, 2}, {1, 2, 1, -0.5, {0.2, 0.1, 0}, true, 0.5, 0}});
  const auto d = lmp::data::read_dataset(tmp.path());
  CHECK(lmp::data::manifest_json(d.manifest) == lmp::data::manifest_json(m));
  REQUIRE(d.motions.size() == 2);
  CHECK(d.motions[0].motion == std::vector<double>{0.1f, -0.2f, 0.3f});  // stored as float32
  CHECK(d.manifest.failure_reasons[std::size_t(d.motions[0].failure)] == "slipped");
}

TEST_CASE("dataset: malformed manifests and chunks are rejected with a message naming the field") {
  const nlohmann::json good = lmp::data::manifest_json(small_manifest());
  const auto rejects = [](const nlohmann::json& j, const std::string& fragment) {
    CAPTURE(fragment);
    CHECK_THROWS_WITH_AS((void)lmp::data::parse_manifest(j.dump(), "dataset.json"), doctest::Contains(fragment.c_str()),
                         lmp::Error);
  };
  CHECK_THROWS_WITH_AS((void)lmp::data::parse_manifest("{", "dataset.json"), doctest::Contains("not valid JSON"), lmp::Error);
  auto j = good;
  j["format"] = "something";
  rejects(j, "not an lmp motion dataset");
  j = good, j["version"] = 2;
  rejects(j, "unsupported version");
  j = good, j["setup"] = "";
  rejects(j, "\"setup\" must name the robot");
  j = good, j["failure_reasons"] = {"contact"};
  rejects(j, "the first \"none\"");
  j = good, j.erase("regression");
  rejects(j, "missing \"regression\"");
  j = good, j.erase("seed");
  rejects(j, "missing \"seed\"");
  j = good, j["motions"] = "many";
  rejects(j, "\"motions\" has the wrong type");
  j = good, j["motions_per_chunk"] = 0;
  rejects(j, "motions_per_chunk out of range");
  j = good, j["columns"][1] = "east";
  rejects(j, "unexpected columns");
  j = good, j["terrains"] = nlohmann::json::array();
  rejects(j, "\"terrains\" must be a non-empty array");
  j = good, j["terrains"][1]["split"] = "test";
  rejects(j, "terrains[1]: unknown split");
  j = good, j["terrains"][0]["generator"] = "noise";
  rejects(j, "terrains[0]: unknown generator");
  j = good, j["terrains"][2]["parameters"]["family"] = "dunes";
  rejects(j, "unknown terrain family");
  j = good, j["terrains"][0]["parameters"]["seed"] = 7.7e30;  // found by the fuzzer: UB before the check
  rejects(j, "\"seed\" has the wrong type");
  j = good, j["motions_per_chunk"] = -3;
  rejects(j, "\"motions_per_chunk\" is out of range");
  j = good, j["terrains"][0]["parameters"].erase("resolution");
  rejects(j, "terrains[0].parameters: missing \"resolution\"");

  lmp::test::TempDir tmp;
  const auto m = small_manifest();
  const lmp::data::DatasetDirectory dir(tmp.path());
  dir.create_or_check(m);
  const auto write_row = [&](std::vector<float> row) {
    const std::size_t shape[] = {2, 9};
    std::vector<float> values = row;
    values.insert(values.end(), row.begin(), row.end());
    lmp::write_npy(dir.chunk_path(0), shape, values);
  };
  write_row({0, 1, 1, 0, 0.08f, 0, 1, 0.08f, 0});
  CHECK(dir.read_chunk(m, 0).size() == 2);
  write_row({7, 1, 1, 0, 0.08f, 0, 1, 0.08f, 0});
  CHECK_THROWS_WITH_AS((void)dir.read_chunk(m, 0), doctest::Contains("row 0, column terrain: no such terrain"), lmp::Error);
  write_row({0, 1, NAN, 0, 0.08f, 0, 1, 0.08f, 0});
  CHECK_THROWS_WITH_AS((void)dir.read_chunk(m, 0), doctest::Contains("column y: not finite"), lmp::Error);
  write_row({0, 1, 1, 0, 0.08f, 0, 0.5f, 0.08f, 0});
  CHECK_THROWS_WITH_AS((void)dir.read_chunk(m, 0), doctest::Contains("column success: must be 0 or 1"), lmp::Error);
  write_row({0, 1, 1, 0, 0.08f, 0, 0, 0.08f, 2});  // the manifest knows none and contact only
  CHECK_THROWS_WITH_AS((void)dir.read_chunk(m, 0), doctest::Contains("column failure: no such reason"), lmp::Error);
  // Records that do not fit the manifest are not written.
  const lmp::data::MotionRecord fine{0, 1, 1, 0, {0.08, 0}, true, 0.08, 0, 0, 0, 0};
  const auto with = [&](auto edit) {
    auto r = fine;
    edit(r);
    return std::vector<lmp::data::MotionRecord>{fine, r};
  };
  CHECK_THROWS_WITH_AS(dir.write_chunk(m, 0, with([](auto& r) { r.motion = {0.08}; })), doctest::Contains("1 motion values"),
                       lmp::Error);
  CHECK_THROWS_WITH_AS(dir.write_chunk(m, 0, with([](auto& r) { r.failure = 5; })), doctest::Contains("failure 5"), lmp::Error);
  CHECK_THROWS_WITH_AS(dir.write_chunk(m, 0, with([](auto& r) { r.terrain = 3; })), doctest::Contains("terrain 3"), lmp::Error);
  CHECK_THROWS_WITH_AS(dir.write_chunk(m, 0, with([](auto& r) { r.regression = NAN; })),
                       doctest::Contains("record 1 holds nan, not a finite float"), lmp::Error);
  CHECK_THROWS_WITH_AS(dir.write_chunk(m, 0, with([](auto& r) { r.x = 1e300; })), doctest::Contains("not a finite float"),
                       lmp::Error);
  CHECK_THROWS_WITH_AS(dir.write_chunk(m, 0, {fine}), doctest::Contains("1 records for a chunk of 2"), lmp::Error);
  // Nor a manifest the reader would reject.
  auto unnamed = m;
  unnamed.failure_reasons = {"fell"};
  CHECK_THROWS_WITH_AS(lmp::data::DatasetDirectory(tmp.path() / "other").create_or_check(unnamed),
                       doctest::Contains("the first \"none\""), lmp::Error);
  write_row({0, 1, 1, 0, 0.08f, 0, 1, 0.08f, 9});
  CHECK_THROWS_WITH_AS((void)dir.read_chunk(m, 0), doctest::Contains("column failure: no such reason"), lmp::Error);
  const std::size_t shape[] = {1, 9};
  lmp::write_npy(dir.chunk_path(0), shape, std::vector<float>(9, 0));
  CHECK_THROWS_WITH_AS((void)dir.read_chunk(m, 0), doctest::Contains("expected 2 x 9"), lmp::Error);
}
