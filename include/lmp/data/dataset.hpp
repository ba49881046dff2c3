// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include <lmp/detail/file.hpp>
#include <lmp/detail/json.hpp>
#include <lmp/error.hpp>
#include <lmp/io/npy.hpp>
#include <lmp/model/setup.hpp>
#include <lmp/terrain/heightmap.hpp>
#include <lmp/terrain/obstacle_maps.hpp>
#include <lmp/terrain/terrain_families.hpp>

namespace lmp::data {

/// Which part of the data a terrain belongs to: datasets are split by terrain (Sec. V).
enum class Split : int { train = 0, validation = 1, evaluation = 2 };
inline constexpr std::array<const char*, 3> split_names{"train", "validation", "evaluation"};

/// How to make a terrain again: the generator and its parameters (patches are cut from the
/// terrain at training time, so a dataset holds only these references and the motions).
struct TerrainRef {
  std::string generator;         ///< "obstacles" (random_obstacle_map) or "family" (generate_terrain)
  ObstacleMapParameters obstacles{};
  TerrainParameters family{};
  Split split = Split::train;

  [[nodiscard]] Heightmap make() const {
    return generator == "obstacles" ? random_obstacle_map(obstacles) : generate_terrain(family);
  }
  /// What kind of ground it is: the terrain family's name, or "obstacles".
  [[nodiscard]] std::string kind() const { return generator == "family" ? std::string(to_string(family.family)) : generator; }
};

/// One labelled local motion from the pose (x, y, theta) on a terrain. What `motion` holds and
/// `regression` means is the setup's (RobotSetup::motion_meaning, regression_meaning): the
/// rover's target (x forward, y left) and duration, the diffdrive's control (v, omega) and
/// distance. `failure` numbers the manifest's failure_reasons (0: none). The end pose, where
/// the motion ended (success or not), is stored only by datasets whose manifest says end_pose.
struct MotionRecord {
  std::uint32_t terrain = 0;
  double x = 0, y = 0, theta = 0;
  std::vector<double> motion{};
  bool success = false;
  double regression = 0;  ///< finite: 0 where the setup has none (a failed rover motion)
  int failure = 0;
  double end_x = 0, end_y = 0, end_theta = 0;
};

/// The columns of a dataset's chunks for motions of `motion_values` numbers: terrain, x, y,
/// theta, motion0 .. motion{k-1}, success, regression, failure [, end_x, end_y, end_theta].
inline std::vector<std::string> columns(std::size_t motion_values, bool end_pose = false) {
  std::vector<std::string> c{"terrain", "x", "y", "theta"};
  for (std::size_t k = 0; k < motion_values; ++k) c.push_back("motion" + std::to_string(k));
  for (const char* name : {"success", "regression", "failure"}) c.emplace_back(name);
  if (end_pose) {
    for (const char* name : {"end_x", "end_y", "end_theta"}) c.emplace_back(name);
  }
  return c;
}

/// What a dataset directory's dataset.json holds.
struct Manifest {
  std::string setup;  ///< the robot's name (RobotSetup::name)
  std::size_t motion_values = 2;  ///< numbers per recorded motion
  std::string motion_meaning{};    ///< what they are, for readers of the files
  std::string regression_meaning{};
  std::vector<std::string> failure_reasons{"none"};
  std::uint64_t seed = 0;
  std::size_t motions = 0;            ///< in the whole dataset
  std::size_t motions_per_chunk = 1000;
  std::vector<TerrainRef> terrains{};
  bool end_pose = false;  ///< the chunks hold each motion's end pose

  [[nodiscard]] std::size_t width() const { return motion_values + (end_pose ? 10 : 7); }

  [[nodiscard]] std::size_t chunks() const { return (motions + motions_per_chunk - 1) / motions_per_chunk; }
  [[nodiscard]] std::size_t chunk_size(std::size_t c) const {
    return std::min(motions_per_chunk, motions - c * motions_per_chunk);
  }
  /// The terrain of chunk c: chunks cycle through the terrains.
  [[nodiscard]] std::size_t chunk_terrain(std::size_t c) const { return c % terrains.size(); }
  /// The seed of chunk c's random choices: the same chunk is the same on any machine or shard.
  [[nodiscard]] std::uint64_t chunk_seed(std::size_t c) const {
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + c + 1;  // splitmix64
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  /// A manifest for setup S's motions, without seed, sizes or terrains.
  template <RobotSetup S>
  static Manifest of() {
    Manifest m{.setup = std::string(S::name), .motion_values = S::motion_values,
               .motion_meaning = std::string(S::motion_meaning), .regression_meaning = std::string(S::regression_meaning),
               .failure_reasons = {}};
    for (const auto& f : S::failure_names) m.failure_reasons.emplace_back(f);
    return m;
  }
};

/// Train / validation / evaluation by terrain, as in the paper (7/2/3 of 12, 3/1/2 of 6):
/// a quarter (at least one) for evaluation, a sixth (at least one) for validation.
/// \throws lmp::Error for fewer than three terrains.
inline std::vector<Split> split_terrains(std::size_t count) {
  if (count < 3) throw Error("dataset: at least 3 terrains are needed to split by terrain, got " + std::to_string(count));
  const auto evaluation = std::max<std::size_t>(1, std::size_t(std::lround(count * 0.25)));
  const auto validation = std::max<std::size_t>(1, std::size_t(std::lround(count / 6.0)));
  std::vector<Split> s(count, Split::train);
  for (std::size_t i = 0; i < evaluation; ++i) s[count - 1 - i] = Split::evaluation;
  for (std::size_t i = 0; i < validation; ++i) s[count - 1 - evaluation - i] = Split::validation;
  return s;
}

namespace detail {
inline nlohmann::json terrain_json(const TerrainRef& t) {
  nlohmann::json j{{"generator", t.generator}, {"split", split_names[std::size_t(t.split)]}};
  if (t.generator == "obstacles") {
    const auto& p = t.obstacles;
    j["parameters"] = {{"size", p.size}, {"resolution", p.resolution}, {"boxes", p.boxes}, {"cylinders", p.cylinders},
                       {"walls", p.walls}, {"low_share", p.low_share}, {"seed", p.seed}};
  } else {
    const auto& p = t.family;
    j["parameters"] = {{"family", to_string(p.family)}, {"size", p.size}, {"cells", p.cells},
                       {"max_height", p.max_height}, {"seed", p.seed}};
  }
  return j;
}

/// A member of the wanted type, checked before any conversion (a float converted to an integer
/// out of its range would be undefined behaviour). \throws lmp::Error naming key and problem.
template <class T>
T get(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) throw Error(where + ": missing \"" + key + "\"");
  const nlohmann::json& v = *it;
  const auto wrong = [&] { return Error(where + ": \"" + key + "\" has the wrong type"); };
  if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string()) throw wrong();
    return v.get<std::string>();
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!v.is_number()) throw wrong();
    const T d = v.get<T>();
    if (!std::isfinite(d)) throw Error(where + ": \"" + key + "\" is not finite");
    return d;
  } else if constexpr (std::is_integral_v<T>) {
    if (!v.is_number_integer()) throw wrong();
    const auto out_of_range = [&] { return Error(where + ": \"" + key + "\" is out of range"); };
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (u > std::uint64_t(std::numeric_limits<T>::max())) throw out_of_range();
      return T(u);
    }
    const auto i = v.get<std::int64_t>();
    if (i < std::int64_t(std::numeric_limits<T>::min()) ||
        (i > 0 && std::uint64_t(i) > std::uint64_t(std::numeric_limits<T>::max()))) {
      throw out_of_range();
    }
    return T(i);
  } else {  // a list of strings
    if (!v.is_array()) throw wrong();
    T list;
    for (const auto& e : v) {
      if (!e.is_string()) throw wrong();
      list.push_back(e.get<std::string>());
    }
    return list;
  }
}

inline TerrainRef terrain_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw Error(where + ": expected an object");
  TerrainRef t;
  t.generator = get<std::string>(j, "generator", where);
  const auto split = get<std::string>(j, "split", where);
  const auto s = std::find(split_names.begin(), split_names.end(), split);
  if (s == split_names.end()) throw Error(where + ": unknown split \"" + split + "\"");
  t.split = Split(s - split_names.begin());
  const auto found = j.find("parameters");
  if (found == j.end() || !found->is_object()) throw Error(where + ": missing \"parameters\"");
  const auto& p = *found;
  const std::string pw = where + ".parameters";
  if (t.generator == "obstacles") {
    t.obstacles = {.size = get<double>(p, "size", pw), .resolution = get<double>(p, "resolution", pw),
                   .boxes = get<int>(p, "boxes", pw), .cylinders = get<int>(p, "cylinders", pw),
                   .walls = get<int>(p, "walls", pw), .low_share = get<double>(p, "low_share", pw),
                   .seed = get<std::uint64_t>(p, "seed", pw)};
  } else if (t.generator == "family") {
    t.family = {.family = terrain_family_from_string(get<std::string>(p, "family", pw)),
                .size = get<double>(p, "size", pw), .cells = get<int>(p, "cells", pw),
                .max_height = get<double>(p, "max_height", pw), .seed = get<std::uint64_t>(p, "seed", pw)};
  } else {
    throw Error(where + ": unknown generator \"" + t.generator + "\" (expected obstacles or family)");
  }
  return t;
}
}  // namespace detail

namespace detail {
/// What every manifest must say of its robot, written or read. \throws lmp::Error.
inline void check_robot_fields(const Manifest& m, const std::string& name) {
  if (m.setup.empty()) throw Error(name + ": \"setup\" must name the robot");
  if (m.motion_values == 0 || m.motion_values > 64) throw Error(name + ": a motion holds 1 to 64 values");
  if (m.failure_reasons.empty() || m.failure_reasons.front() != "none" || m.failure_reasons.size() > 256) {
    throw Error(name + ": \"failure_reasons\" must list up to 256 reasons, the first \"none\"");
  }
}
}  // namespace detail

inline nlohmann::json manifest_json(const Manifest& m) {
  nlohmann::json terrains = nlohmann::json::array();
  for (const auto& t : m.terrains) terrains.push_back(detail::terrain_json(t));
  return {{"format", "lmp-motions"},
          {"version", 1},
          {"setup", m.setup},
          {"seed", m.seed},
          {"motions", m.motions},
          {"motions_per_chunk", m.motions_per_chunk},
          {"columns", columns(m.motion_values, m.end_pose)},
          {"motion", m.motion_meaning},
          {"regression", m.regression_meaning},
          {"failure_reasons", m.failure_reasons},
          {"terrains", terrains}};
}

/// Parses dataset.json's text. \throws lmp::Error naming the file and the field.
inline Manifest parse_manifest(std::string_view text, const std::string& name) {
  const nlohmann::json j = lmp::detail::parse_json(text, name);
  if (!j.is_object()) throw Error(name + ": expected an object");
  if (detail::get<std::string>(j, "format", name) != "lmp-motions") throw Error(name + ": not an lmp motion dataset");
  if (detail::get<int>(j, "version", name) != 1) throw Error(name + ": unsupported version (this lmp reads version 1)");
  Manifest m;
  m.setup = detail::get<std::string>(j, "setup", name);
  if (m.setup.empty()) throw Error(name + ": \"setup\" must name the robot");
  m.seed = detail::get<std::uint64_t>(j, "seed", name);
  m.motions = detail::get<std::size_t>(j, "motions", name);
  m.motions_per_chunk = detail::get<std::size_t>(j, "motions_per_chunk", name);
  if (m.motions_per_chunk == 0 || m.motions_per_chunk > 10'000'000) throw Error(name + ": motions_per_chunk out of range");
  if (m.motions > std::size_t(1) << 40) throw Error(name + ": \"motions\" out of range");
  const auto names = detail::get<std::vector<std::string>>(j, "columns", name);
  m.end_pose = !names.empty() && names.back() == "end_theta";
  const std::size_t fixed = m.end_pose ? 10 : 7;
  m.motion_values = names.size() > fixed ? names.size() - fixed : 0;
  if (m.motion_values == 0 || m.motion_values > 64 || names != columns(m.motion_values, m.end_pose)) {
    throw Error(name + ": unexpected columns (this lmp reads terrain, x, y, theta, motion0 .. motionK, success, "
                       "regression, failure [, end_x, end_y, end_theta])");
  }
  m.motion_meaning = detail::get<std::string>(j, "motion", name);
  m.regression_meaning = detail::get<std::string>(j, "regression", name);
  m.failure_reasons = detail::get<std::vector<std::string>>(j, "failure_reasons", name);
  detail::check_robot_fields(m, name);
  const auto it = j.find("terrains");
  if (it == j.end() || !it->is_array() || it->empty()) throw Error(name + ": \"terrains\" must be a non-empty array");
  for (std::size_t i = 0; i < it->size(); ++i) {
    m.terrains.push_back(detail::terrain_from_json((*it)[i], name + ": terrains[" + std::to_string(i) + "]"));
  }
  return m;
}

/// A dataset directory: dataset.json and chunks/chunk-NNNNNN.npy (float32 [n, columns]).
class DatasetDirectory {
 public:
  explicit DatasetDirectory(std::filesystem::path root) : root_(std::move(root)) {}

  [[nodiscard]] std::filesystem::path manifest_path() const { return root_ / "dataset.json"; }
  [[nodiscard]] std::filesystem::path chunk_path(std::size_t c) const {
    char name[32];
    std::snprintf(name, sizeof name, "chunk-%06zu.npy", c);
    return root_ / "chunks" / name;
  }
  [[nodiscard]] bool has_chunk(std::size_t c) const { return std::filesystem::exists(chunk_path(c)); }

  [[nodiscard]] Manifest read_manifest() const {
    const auto bytes = lmp::detail::read_file(manifest_path());
    return parse_manifest({reinterpret_cast<const char*>(bytes.data()), bytes.size()}, manifest_path().string());
  }

  /// Writes the manifest, or checks that the one already there describes the same dataset (so
  /// that a resumed or sharded collection cannot mix two datasets). \throws lmp::Error if not.
  void create_or_check(const Manifest& m) const {
    detail::check_robot_fields(m, manifest_path().string());
    if (m.terrains.empty() || m.motions_per_chunk == 0) {
      throw Error(manifest_path().string() + ": a dataset needs terrains and motions per chunk");
    }
    std::filesystem::create_directories(root_ / "chunks");
    if (std::filesystem::exists(manifest_path())) {
      if (manifest_json(read_manifest()) != manifest_json(m)) {
        throw Error(root_.string() + " holds a different dataset (other setup, seed, sizes or terrains); "
                                     "write this one into another directory");
      }
      return;
    }
    lmp::detail::write_file_atomically(manifest_path(), manifest_json(m).dump(1) + "\n");
  }

  /// Writes chunk c atomically: a chunk file that exists is complete, so nothing is written
  /// that the reader would reject. \throws lmp::Error if the records do not fit the manifest
  /// (their count, terrain, motion size, failure reason) or a value is not a finite float.
  void write_chunk(const Manifest& m, std::size_t c, const std::vector<MotionRecord>& records) const {
    const std::string where = chunk_path(c).string();
    if (c >= m.chunks() || records.size() != m.chunk_size(c)) {
      throw Error(where + ": " + std::to_string(records.size()) + " records for a chunk of " +
                  std::to_string(c < m.chunks() ? m.chunk_size(c) : 0));
    }
    const std::size_t width = m.width();
    std::vector<float> values;
    values.reserve(records.size() * width);
    const auto put = [&](double v, std::size_t row) {
      if (!std::isfinite(v) || std::abs(v) > double(std::numeric_limits<float>::max())) {
        throw Error(where + ": record " + std::to_string(row) + " holds " + std::to_string(v) + ", not a finite float");
      }
      values.push_back(float(v));
    };
    for (std::size_t i = 0; i < records.size(); ++i) {
      const auto& r = records[i];
      if (r.motion.size() != m.motion_values || r.failure < 0 || std::size_t(r.failure) >= m.failure_reasons.size() ||
          r.terrain >= m.terrains.size()) {
        throw Error(where + ": record " + std::to_string(i) + " (terrain " + std::to_string(r.terrain) + ", " +
                    std::to_string(r.motion.size()) + " motion values, failure " + std::to_string(r.failure) +
                    ") does not fit the " + m.setup + " dataset");
      }
      for (const double v : {double(r.terrain), r.x, r.y, r.theta}) put(v, i);
      for (const double v : r.motion) put(v, i);
      for (const double v : {r.success ? 1.0 : 0.0, r.regression, double(r.failure)}) put(v, i);
      if (m.end_pose) {
        for (const double v : {r.end_x, r.end_y, r.end_theta}) put(v, i);
      }
    }
    const std::size_t shape[] = {records.size(), width};
    write_npy(chunk_path(c), shape, values);
  }

  /// Reads chunk c and checks every value. \throws lmp::Error naming the file, row and column.
  [[nodiscard]] std::vector<MotionRecord> read_chunk(const Manifest& m, std::size_t c) const {
    const auto path = chunk_path(c);
    const NpyArray a = read_npy(path);
    const auto names = columns(m.motion_values, m.end_pose);
    const std::size_t k = m.motion_values, success = k + 4, failure = k + 6;
    if (a.shape.size() != 2 || a.shape[1] != names.size() || a.shape[0] != m.chunk_size(c)) {
      std::string shape;
      for (const auto d : a.shape) shape += (shape.empty() ? "" : " x ") + std::to_string(d);
      throw Error(path.string() + ": shape " + shape + ", expected " + std::to_string(m.chunk_size(c)) + " x " +
                  std::to_string(names.size()));
    }
    std::vector<MotionRecord> records(a.shape[0]);
    for (std::size_t i = 0; i < records.size(); ++i) {
      const float* row = a.data.data() + i * names.size();
      const auto bad = [&](std::size_t column, const char* why) {
        return Error(path.string() + ": row " + std::to_string(i) + ", column " + names[column] + ": " + why);
      };
      for (std::size_t column = 0; column < names.size(); ++column) {
        if (!std::isfinite(row[column])) throw bad(column, "not finite");
      }
      if (row[0] < 0 || row[0] >= float(m.terrains.size()) || row[0] != std::floor(row[0])) throw bad(0, "no such terrain");
      if (row[success] != 0 && row[success] != 1) throw bad(success, "must be 0 or 1");
      if (row[failure] < 0 || row[failure] >= float(m.failure_reasons.size()) || row[failure] != std::floor(row[failure])) {
        throw bad(failure, "no such reason");
      }
      records[i] = {std::uint32_t(row[0]), row[1], row[2], row[3], std::vector<double>(row + 4, row + 4 + k),
                    row[success] == 1, row[k + 5], int(row[failure])};
      if (m.end_pose) records[i].end_x = row[k + 7], records[i].end_y = row[k + 8], records[i].end_theta = row[k + 9];
    }
    return records;
  }

 private:
  std::filesystem::path root_;
};

/// Every motion of a dataset, with its manifest. \throws lmp::Error if a chunk is missing or bad.
struct Dataset {
  Manifest manifest;
  std::vector<MotionRecord> motions;
};

inline Dataset read_dataset(const std::filesystem::path& root) {
  const DatasetDirectory dir(root);
  Dataset d{dir.read_manifest(), {}};
  d.motions.reserve(d.manifest.motions);
  for (std::size_t c = 0; c < d.manifest.chunks(); ++c) {
    if (!dir.has_chunk(c)) {
      throw Error(root.string() + ": chunk " + std::to_string(c) + " of " + std::to_string(d.manifest.chunks()) +
                  " is missing (resume the collection that made it, e.g. the same lmp collect command)");
    }
    const auto chunk = dir.read_chunk(d.manifest, c);
    d.motions.insert(d.motions.end(), chunk.begin(), chunk.end());
  }
  return d;
}

}  // namespace lmp::data
