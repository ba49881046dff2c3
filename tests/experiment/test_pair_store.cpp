// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <filesystem>
#include <random>
#include <string>

#include <lmp/experiment/pair_store.hpp>
#include <lmp/sim/failure.hpp>

using namespace lmp;
using namespace lmp::experiment;

namespace {

// A random trial: a path of 1..6 motions, run up to a random failure or to its end.
PathTrial random_trial(std::mt19937& g) {
  std::uniform_real_distribution<double> u(0, 1);
  PathTrial t;
  t.solved = u(g) < 0.8;
  if (!t.solved) return t;
  const std::size_t n = 1 + std::size_t(u(g) * 6);
  for (std::size_t k = 0; k <= n; ++k) t.path.push_back({10 * u(g), 10 * u(g)});
  for (std::size_t k = 0; k < n; ++k) t.predicted_success.push_back(u(g)), t.predicted_duration.push_back(5 * u(g));
  t.run.planned = n;
  for (std::size_t k = 0; k < n; ++k) {
    const bool ok = u(g) < 0.85;
    t.run.segments.push_back({ok, ok ? 0 : 1 + int(u(g) * 5), 4 * u(g), {u(g), u(g), u(g) - 0.5}});
    if (!ok) break;
  }
  return t;
}

struct TempDir {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("lmp-pairs-" + std::to_string(std::random_device{}()));
  ~TempDir() { std::filesystem::remove_all(path); }
};

}  // namespace

TEST_CASE("pair store: stored pairs analyse exactly as the trials that made them") {
  std::mt19937 g(7);
  TempDir dir;
  const nlohmann::json parameters{{"seed", 3}, {"pairs", 40}};
  const PairStore store(dir.path, parameters);
  std::vector<PathTrial> trials;
  for (std::size_t i = 0; i < 40; ++i) {
    PairResult r{{double(i), 1.0 / 3.0}, {2.0, 1e-17}, {{"cnn", random_trial(g)}}};
    trials.push_back(r.trials["cnn"]);
    store.save(i, r, sim::failure_names);
  }
  CHECK(store.missing(41) == std::vector<std::size_t>{40});
  std::vector<PathTrial> read;
  for (std::size_t i = 0; i < 40; ++i) {
    const auto r = store.load(i, sim::failure_names);
    REQUIRE(r);
    CHECK(r->start.x() == double(i));
    CHECK(r->start.y() == 1.0 / 3.0);  // doubles come back bit for bit
    CHECK(r->goal.y() == 1e-17);
    read.push_back(r->trials.at("cnn"));
  }
  // The oracle: the report of the trials in memory, as JSON.
  CHECK(report_json(analyse(read), read, sim::failure_names).dump() == report_json(analyse(trials), trials, sim::failure_names).dump());
  CHECK_FALSE(store.load(40, sim::failure_names));
}

TEST_CASE("pair store: a directory of another experiment is refused, naming what differs") {
  TempDir dir;
  const PairStore first(dir.path, {{"seed", 3}, {"pairs", 40}});
  CHECK_NOTHROW(PairStore(dir.path, {{"seed", 3}, {"pairs", 40}}));
  CHECK_THROWS_WITH_AS(PairStore(dir.path, {{"seed", 4}, {"pairs", 40}}), doctest::Contains("\"seed\": 3 there, 4 here"), Error);
  CHECK_THROWS_WITH_AS(PairStore::read_parameters(dir.path / "none"), doctest::Contains("no parameters.json"), Error);
  // A parameter only one side has is named from either side (optional ones are stored when set).
  CHECK_THROWS_WITH_AS(PairStore(dir.path, {{"seed", 3}, {"pairs", 40}, {"weight", 1}}), doctest::Contains("\"weight\": none there, 1 here"), Error);
  TempDir other;
  const PairStore weighted(other.path, {{"seed", 3}, {"pairs", 40}, {"weight", 1}});
  CHECK_THROWS_WITH_AS(PairStore(other.path, {{"seed", 3}, {"pairs", 40}}), doctest::Contains("\"weight\": 1 there, none here"), Error);
}

TEST_CASE("pair store: an experiment grows to more pairs, keeping its finished ones; it does not shrink") {
  std::mt19937 g(3);
  TempDir dir;
  const PairStore first(dir.path, {{"seed", 3}, {"pairs", 2}});
  const PairResult r{{1, 2}, {3, 4}, {{"cnn", random_trial(g)}}};
  first.save(1, r, sim::failure_names);
  const PairStore grown(dir.path, {{"seed", 3}, {"pairs", 5}});
  CHECK(PairStore::read_parameters(dir.path) == nlohmann::json{{"seed", 3}, {"pairs", 5}});
  CHECK(grown.missing(5) == std::vector<std::size_t>{0, 2, 3, 4});
  CHECK(report_json(analyse({grown.load(1, sim::failure_names)->trials.at("cnn")}), {r.trials.at("cnn")}, sim::failure_names) ==
        report_json(analyse({r.trials.at("cnn")}), {r.trials.at("cnn")}, sim::failure_names));
  CHECK_THROWS_WITH_AS(PairStore(dir.path, {{"seed", 3}, {"pairs", 4}}),
                       doctest::Contains("holds an experiment of 5 pairs, more than the 4 asked for"), Error);
  // Growing with another parameter is another experiment: the message names that one.
  CHECK_THROWS_WITH_AS(PairStore(dir.path, {{"seed", 4}, {"pairs", 9}}), doctest::Contains("\"seed\": 3 there, 4 here"), Error);
  CHECK(PairStore::read_parameters(dir.path)["pairs"] == 5);
}

TEST_CASE("pair store: a reader reads another run's pairs and writes nothing") {
  std::mt19937 g(4);
  TempDir dir;
  const PairStore writer(dir.path, {{"seed", 3}, {"pairs", 2}});
  const PairResult r{{1, 2}, {3, 4}, {{"cnn", random_trial(g)}}};
  writer.save(0, r, sim::failure_names);
  const PairStore reader = PairStore::reader(dir.path);
  CHECK(reader.missing(2) == std::vector<std::size_t>{1});
  CHECK(pair_result_json(*reader.load(0, sim::failure_names), sim::failure_names) == pair_result_json(r, sim::failure_names));
  CHECK_THROWS_WITH_AS(reader.save(1, r, sim::failure_names), doctest::Contains("opened read only"), Error);
  CHECK_FALSE(reader.has(1));
  // A directory without an experiment is refused, and not created.
  CHECK_THROWS_WITH_AS(PairStore::reader(dir.path / "none"), doctest::Contains("no parameters.json"), Error);
  CHECK_FALSE(std::filesystem::exists(dir.path / "none"));
}

TEST_CASE("pair results: malformed ones are named") {
  const auto error_of = [](const std::string& text) {
    try {
      (void)parse_pair_result(text, sim::failure_names, "p.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string pair = R"({"start": [0, 0], "goal": [1, 1], "trials": {"cnn": )";
  const std::string path = R"("solved": true, "path": [[0, 0], [1, 1]], "predicted_success": [0.9], "predicted_duration": [2])";
  const auto run = [&](const std::string& segments) { return pair + "{" + path + R"(, "run": {"segments": )" + segments + "}}}}"; };
  CHECK(error_of(run(R"([{"success": true, "failure": "none", "duration": 2, "end": [1, 1, 0]}])")) == "no error");
  CHECK(error_of("{") .find("p.json: not valid JSON") == 0);
  CHECK(error_of(R"({"start": [0], "goal": [1, 1], "trials": {}})") == "p.json.start: expected [x, y]");
  CHECK(error_of(pair + R"({"solved": 1}}})") == "p.json.trials.cnn.solved: expected true or false");
  CHECK(error_of(pair + "{" + R"("solved": true, "path": [[0, 0]], "predicted_success": [0.9], "predicted_duration": [2], "run": {"segments": []}}}})")
            .find("n + 1 states") != std::string::npos);
  CHECK(error_of(run(R"([{"success": true, "failure": "melted", "duration": 2, "end": [1, 1, 0]}])")) ==
        "p.json.trials.cnn.run.segments[0].failure: not one of the setup's failure names");
  CHECK(error_of(run(R"([{"success": true, "failure": "stuck", "duration": 2, "end": [1, 1, 0]}])")).find("exactly when") != std::string::npos);
  CHECK(error_of(run(R"([{"success": true, "failure": "none", "duration": -2, "end": [1, 1, 0]}])")).find("must lie in [0 s, a day]") != std::string::npos);
  CHECK(error_of(pair + "{" + R"("solved": true, "path": [[0, 0], [1, 1e9]], "predicted_success": [0.9], "predicted_duration": [2], "run": {"segments": []}}}})").find("beyond a kilometre") != std::string::npos);
  CHECK(error_of(pair + "{" + R"("solved": true, "path": [[0, 0], [1, 1]], "predicted_success": [0.9], "predicted_duration": [1e20], "run": {"segments": []}}}})").find("predicted_duration: must lie") != std::string::npos);
  CHECK(error_of(run(R"([])")).find("stopped before the plan's end without a failure") != std::string::npos);
  CHECK(error_of(run(R"([{"success": true, "failure": "none", "duration": 2, "end": [1, 1, 0]},
                         {"success": true, "failure": "none", "duration": 2, "end": [1, 1, 0]}])"))
            .find("more motions ran than were planned") != std::string::npos);
}
