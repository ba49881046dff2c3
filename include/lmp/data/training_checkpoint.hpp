// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <vector>

#include <lmp/detail/file.hpp>
#include <lmp/error.hpp>
#include <lmp/nn/adam.hpp>
#include <lmp/nn/safetensors.hpp>

namespace lmp::data {

/// What one epoch did.
struct EpochReport {
  int epoch = 0;
  double train_loss = 0;
  double validation_loss = 0;
  double validation_auc = 0;
  double seconds = 0;
};

/// Everything training needs to go on after its last finished epoch as if it had never stopped
/// (fit() writes one after every epoch when asked): the epochs' reports, the current and the
/// best parameters, early stopping's state and the optimiser's. `options` are the settings the
/// run must be resumed with (batch, seed, threads, ...), as text.
struct TrainingCheckpoint {
  std::vector<EpochReport> reports;
  std::vector<float> parameters, best;
  double best_loss = std::numeric_limits<double>::infinity();  ///< infinite: no finite loss yet
  int since_best = 0;
  nn::Adam::State optimiser;
  std::map<std::string, std::string> options;
};

namespace detail {
inline constexpr const char* checkpoint_state_key = "lmp_training_state";
}

/// A checkpoint as the bytes of a safetensors file: parameters and best (F32), Adam's moments
/// (F64), and the rest as JSON in its metadata (nlohmann writes doubles so they read back exactly).
inline std::string encode_checkpoint(const TrainingCheckpoint& c) {
  nlohmann::json reports = nlohmann::json::array();
  for (const auto& r : c.reports) {
    reports.push_back({r.epoch, r.train_loss, r.validation_loss, r.validation_auc, r.seconds});
  }
  const nlohmann::json state{{"reports", reports},
                             {"best_loss", std::isfinite(c.best_loss) ? nlohmann::json(c.best_loss) : nlohmann::json(nullptr)},
                             {"since_best", c.since_best},
                             {"steps", c.optimiser.steps},
                             {"options", c.options}};
  const std::vector<nn::FloatTensor> floats{{"parameters", {c.parameters.size()}, c.parameters}, {"best", {c.best.size()}, c.best}};
  const std::vector<nn::DoubleTensor> doubles{{"adam_m", {c.optimiser.m.size()}, c.optimiser.m},
                                              {"adam_v", {c.optimiser.v.size()}, c.optimiser.v}};
  return nn::encode_safetensors(floats, {{detail::checkpoint_state_key, state.dump()}}, doubles);
}

/// Parses a checkpoint's bytes strictly; `name` labels errors. \throws lmp::Error naming what is
/// missing or malformed (every tensor of one length, every report of five numbers, ...).
inline TrainingCheckpoint parse_checkpoint(std::span<const std::uint8_t> bytes, const std::string& name) {
  const nn::Safetensors file = nn::parse_safetensors(bytes, name);
  const auto fail = [&](const std::string& what) -> Error { return Error(name + ": not a training checkpoint: " + what); };
  const auto tensor = [&](const char* key) -> const nn::SafeTensor& {
    const auto it = file.tensors.find(key);
    if (it == file.tensors.end()) throw fail(std::string("no tensor '") + key + "'");
    return it->second;
  };
  TrainingCheckpoint c;
  c.parameters = tensor("parameters").floats(name);
  c.best = tensor("best").floats(name);
  c.optimiser.m = tensor("adam_m").doubles(name);
  c.optimiser.v = tensor("adam_v").doubles(name);
  const std::size_t n = c.parameters.size();
  if (c.best.size() != n || c.optimiser.m.size() != n || c.optimiser.v.size() != n) throw fail("tensors of different lengths");
  const auto found = file.metadata.find(detail::checkpoint_state_key);
  if (found == file.metadata.end()) throw fail(std::string("no '") + detail::checkpoint_state_key + "' metadata");
  const nlohmann::json state = nlohmann::json::parse(found->second, nullptr, false);
  if (state.is_discarded() || !state.is_object()) throw fail("its state is not a JSON object");
  const auto field = [&](const char* key) -> const nlohmann::json& {
    if (!state.contains(key)) throw fail(std::string("its state lacks '") + key + "'");
    return state[key];
  };
  const auto& reports = field("reports");
  if (!reports.is_array()) throw fail("'reports' is not an array");
  for (const auto& r : reports) {
    // JSON has no NaN: a loss that was not finite is written as null and read back as NaN.
    if (!r.is_array() || r.size() != 5 || !r[0].is_number_integer() ||
        !std::all_of(r.begin() + 1, r.end(), [](const nlohmann::json& v) { return v.is_number() || v.is_null(); })) {
      throw fail("a report is not [epoch, train loss, validation loss, validation AUC, seconds]");
    }
    const auto epoch = r[0].get<std::int64_t>();
    if (epoch != std::int64_t(c.reports.size()) + 1) throw fail("its reports are not epochs 1, 2, ...");
    const auto number = [](const nlohmann::json& v) { return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>(); };
    c.reports.push_back({int(epoch), number(r[1]), number(r[2]), number(r[3]), number(r[4])});
  }
  const auto& best_loss = field("best_loss");
  if (!best_loss.is_null() && !best_loss.is_number()) throw fail("'best_loss' is not a number");
  if (best_loss.is_number()) c.best_loss = best_loss.get<double>();
  const auto& since_best = field("since_best");
  const auto& steps = field("steps");
  if (!since_best.is_number_integer() || !steps.is_number_integer()) throw fail("'since_best' and 'steps' must be integers");
  if (since_best.get<std::int64_t>() < 0 || since_best.get<std::int64_t>() > std::int64_t(c.reports.size()) ||
      steps.get<std::int64_t>() < 0) {
    throw fail("'since_best' or 'steps' out of range");
  }
  c.since_best = int(since_best.get<std::int64_t>());
  c.optimiser.steps = long(steps.get<std::int64_t>());
  const auto& options = field("options");
  if (!options.is_object()) throw fail("'options' is not an object");
  for (const auto& [key, value] : options.items()) {
    if (!value.is_string()) throw fail("option '" + key + "' is not text");
    c.options[key] = value.get<std::string>();
  }
  return c;
}

/// Writes the checkpoint atomically (a temporary file renamed over `path`), so that an
/// interruption leaves the previous checkpoint or the new one, never a torn file.
inline void write_checkpoint(const std::filesystem::path& path, const TrainingCheckpoint& c) {
  lmp::detail::write_file_atomically(path, encode_checkpoint(c));
}

inline TrainingCheckpoint read_checkpoint(const std::filesystem::path& path) {
  return parse_checkpoint(lmp::detail::read_file(path), path.string());
}

}  // namespace lmp::data
