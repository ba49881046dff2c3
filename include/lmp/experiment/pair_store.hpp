// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <lmp/detail/file.hpp>
#include <lmp/detail/json.hpp>
#include <lmp/error.hpp>
#include <lmp/experiment/pair_result.hpp>

namespace lmp::experiment {

/// The finished pairs of one experiment, a file each (`pair-000012.json`) in one directory beside
/// `parameters.json`, the experiment's definition. A pair's file appears whole (written, then
/// renamed) once all its trials are done, so a run killed at any moment loses only the pairs it
/// was working on; runs and shards with the same parameters share the directory, and one with
/// other parameters is refused rather than mixed in. An experiment may grow: a run asking for
/// more `"pairs"`, its other parameters the same, raises the count and keeps the pairs finished
/// (the caller makes pair k independent of the count, as lmp experiment paths does: its pairs
/// are drawn one after another, and each pair's seeds depend on k alone).
class PairStore {
 public:
  /// Opens `dir`, creating it and its parameters.json if it has none, or raising its pair count
  /// to `parameters`'s.
  /// \throws lmp::Error if `dir` holds an experiment with other parameters, naming the first
  /// that differs, or with more pairs than `parameters` asks for.
  PairStore(std::filesystem::path dir, const nlohmann::json& parameters) : dir_(std::move(dir)) {
    std::filesystem::create_directories(dir_);
    const auto file = dir_ / "parameters.json";
    if (!std::filesystem::exists(file)) {
      lmp::detail::write_file_atomically(file, parameters.dump(1) + "\n");
      return;
    }
    const nlohmann::json stored = read_parameters(dir_);
    if (stored == parameters) return;
    const nlohmann::json grown = with_pairs_of(stored, parameters);
    if (grown == parameters) {
      if (parameters["pairs"].get<std::size_t>() < stored["pairs"].get<std::size_t>()) {
        throw Error(dir_.string() + " holds an experiment of " + stored["pairs"].dump() + " pairs, more than the " +
                    parameters["pairs"].dump() + " asked for: ask for at least " + stored["pairs"].dump());
      }
      lmp::detail::write_file_atomically(file, parameters.dump(1) + "\n");
      return;
    }
    std::string differs = "the parameters";
    for (const auto& [key, value] : parameters.items()) {  // not the pair count, which may grow
      if (!grown.contains(key) || grown[key] != value) {
        differs = "\"" + key + "\": " + (grown.contains(key) ? grown[key].dump() : "none") + " there, " + value.dump() + " here";
        break;
      }
    }
    for (const auto& [key, value] : grown.items()) {  // or one that only the stored experiment has
      if (differs != "the parameters") break;
      if (!parameters.contains(key)) differs = "\"" + key + "\": " + value.dump() + " there, none here";
    }
    throw Error(dir_.string() + " holds pairs of another experiment (" + differs +
                "); use another output directory, or the same options to resume it");
  }

  /// `dir`'s pairs opened only to read them, so that they may be another run's while it runs:
  /// creates nothing, and save() throws. \throws lmp::Error if `dir` holds no experiment.
  static PairStore reader(std::filesystem::path dir) {
    read_parameters(dir);
    return PairStore(std::move(dir), ReadOnly{});
  }

  /// The parameters stored in `dir`. \throws lmp::Error if there are none or they do not read.
  static nlohmann::json read_parameters(const std::filesystem::path& dir) {
    const auto file = dir / "parameters.json";
    if (!std::filesystem::exists(file)) throw Error(dir.string() + ": no parameters.json: not the pairs of an experiment");
    const auto bytes = lmp::detail::read_file(file);
    nlohmann::json j = lmp::detail::parse_json({reinterpret_cast<const char*>(bytes.data()), bytes.size()}, file.string());
    if (!j.is_object()) throw Error(file.string() + ": expected an object");
    return j;
  }

  [[nodiscard]] const std::filesystem::path& directory() const { return dir_; }
  [[nodiscard]] std::filesystem::path file(std::size_t pair) const {
    char name[32];
    std::snprintf(name, sizeof name, "pair-%06zu.json", pair);
    return dir_ / name;
  }
  [[nodiscard]] bool has(std::size_t pair) const { return std::filesystem::exists(file(pair)); }

  /// Stores a finished pair (safe from several threads for different pairs).
  template <class Names>
  void save(std::size_t pair, const PairResult& r, const Names& failure_names) const {
    if (read_only_) throw Error(dir_.string() + ": opened read only, not to store pair " + std::to_string(pair));
    lmp::detail::write_file_atomically(file(pair), pair_result_json(r, failure_names).dump() + "\n");
  }

  /// The stored pair, none if it is not finished. \throws lmp::Error naming the file if it does
  /// not read (remove it and the pair runs again).
  template <class Names>
  std::optional<PairResult> load(std::size_t pair, const Names& failure_names) const {
    const auto path = file(pair);
    if (!std::filesystem::exists(path)) return std::nullopt;
    const auto bytes = lmp::detail::read_file(path);
    try {
      return parse_pair_result({reinterpret_cast<const char*>(bytes.data()), bytes.size()}, failure_names, path.string());
    } catch (const Error& e) {
      throw Error(std::string(e.what()) + " (remove the file to run the pair again)");
    }
  }

  /// The pairs of [0, count) finished, or with `done` false those not finished yet.
  [[nodiscard]] std::vector<std::size_t> finished(std::size_t count, bool done = true) const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < count; ++i) {
      if (has(i) == done) out.push_back(i);
    }
    return out;
  }
  [[nodiscard]] std::vector<std::size_t> missing(std::size_t count) const { return finished(count, false); }

 private:
  /// `stored` with the pair count of `asked`, if both have one (a whole number, >= 0).
  static nlohmann::json with_pairs_of(nlohmann::json stored, const nlohmann::json& asked) {
    const auto count = [](const nlohmann::json& j) {
      return j.contains("pairs") && j["pairs"].is_number_integer() && j["pairs"] >= 0;  // integer: signed or unsigned
    };
    if (count(stored) && count(asked)) stored["pairs"] = asked["pairs"];
    return stored;
  }

  struct ReadOnly {};
  PairStore(std::filesystem::path dir, ReadOnly) : dir_(std::move(dir)), read_only_(true) {}

  std::filesystem::path dir_;
  bool read_only_ = false;
};

}  // namespace lmp::experiment
