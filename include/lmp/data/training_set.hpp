// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <lmp/data/dataset.hpp>
#include <lmp/data/training_checkpoint.hpp>
#include <lmp/eval/metrics.hpp>
#include <lmp/model/setup.hpp>
#include <lmp/nn/initialise.hpp>
#include <lmp/nn/training.hpp>
#include <lmp/random.hpp>
#include <lmp/terrain/patch.hpp>

namespace lmp::data {

/// Whether record r has a regression label for setup S (a failed rover motion has no duration).
template <RobotSetup S>
bool has_regression(const MotionRecord& r) {
  return r.success || S::regression_on_failure;
}

/// The motions of a dataset with their terrains, for a setup: cuts each record's patch from
/// its terrain on demand (datasets hold no patches).
template <RobotSetup Setup>
class TrainingSet {
 public:
  using Net = typename Setup::Net;
  static constexpr int patch_size = Net::patch_size;

  /// Refers to `dataset`, which must outlive it.
  /// \throws lmp::Error if the dataset was collected for another setup, or a record does not
  /// fit it (a dataset built by hand).
  explicit TrainingSet(const Dataset& dataset) : dataset_(dataset) {
    const auto& m = dataset.manifest;
    if (m.setup != Setup::name) {
      throw Error("training: the dataset holds " + m.setup + " motions, not " + std::string(Setup::name) + " ones");
    }
    if (m.motion_values != Setup::motion_values) {
      throw Error("training: the dataset's motions hold " + std::to_string(m.motion_values) + " values, the " +
                  std::string(Setup::name) + "'s " + std::to_string(Setup::motion_values));
    }
    for (std::size_t i = 0; i < dataset.motions.size(); ++i) {
      const auto& r = dataset.motions[i];
      if (r.terrain >= m.terrains.size() || r.motion.size() != Setup::motion_values) {
        throw Error("training: record " + std::to_string(i) + " has no terrain or motion of this dataset");
      }
    }
    for (const auto& t : m.terrains) terrains_.push_back(t.make());
  }
  explicit TrainingSet(Dataset&&) = delete;  // it would refer to a temporary

  [[nodiscard]] const Dataset& dataset() const { return dataset_; }

  /// The numbers of the records on terrains of the given split.
  [[nodiscard]] std::vector<std::size_t> split(Split which) const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < dataset_.motions.size(); ++i) {
      if (dataset_.manifest.terrains[dataset_.motions[i].terrain].split == which) out.push_back(i);
    }
    return out;
  }

  /// Training samples for records `ids`, their patches cut into `patches` (resized to fit). An
  /// id of n + i, n the number of records, stands for record i mirrored left to right (see
  /// mirrored()).
  void samples(std::span<const std::size_t> ids, std::vector<float>& patches,
               std::vector<nn::TrainingSample<Net>>& out) const {
    patches.resize(ids.size() * Net::patch_values);
    out.clear();
    Patch<patch_size> patch;
    const std::size_t n = dataset_.motions.size();
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const bool mirror = ids[k] >= n;
      const MotionRecord& r = dataset_.motions[mirror ? ids[k] - n : ids[k]];
      extract_patch<patch_size>(terrains_[r.terrain], {r.x, r.y}, r.theta, Setup::geometry, patch);
      if (mirror) patch.rowwise().reverseInPlace();  // columns run to the robot's right
      std::copy(patch.data(), patch.data() + Net::patch_values, patches.begin() + std::ptrdiff_t(k * Net::patch_values));
      auto motion = Setup::network_motion(r.motion);
      if constexpr (Setup::mirror_symmetric) {
        if (mirror) motion = Setup::mirror(motion);
      }
      out.push_back({patches.data() + k * Net::patch_values, motion, r.success, has_regression<Setup>(r),
                     float(r.regression)});
    }
  }

  /// The ids of the mirrored copies of records `ids`: a robot that is left-right symmetric
  /// (the rover, not the diffdrive with its arm on the right) meets the mirrored terrain with
  /// the mirrored motion as it met the original, which doubles the training data. The patch's
  /// cells sit at -s/2 .. s/2 - 1 across, so the mirror image is shifted by one cell (2 cm).
  [[nodiscard]] std::vector<std::size_t> mirrored(std::span<const std::size_t> ids) const
    requires(Setup::mirror_symmetric)
  {
    std::vector<std::size_t> out;
    for (const std::size_t i : ids) out.push_back(i + dataset_.motions.size());
    return out;
  }

 private:
  const Dataset& dataset_;
  std::vector<Heightmap> terrains_;
};

/// Knobs of fit().
struct FitOptions {
  int epochs = 30;
  std::size_t batch = 64;
  double learning_rate = 1e-3;  ///< Adam (the paper's)
  std::uint64_t seed = 0;
  int threads = 1;
  int patience = 4;  ///< epochs without a better validation loss before stopping early
  /// After every epoch without a better validation loss, the learning rate is multiplied by
  /// this (a step decay on plateaus; 1 keeps it constant).
  double learning_rate_decay = 1;
  std::optional<double> regression_weight{};  ///< of the squared error in the loss; default: the setup's
  std::optional<bool> mirror{};  ///< add the mirrored training motions; default: if the setup is mirror-symmetric
  /// Train on the first this many training terrains only (in the manifest's order; default:
  /// all), e.g. to measure how the model grows with its data.
  std::optional<std::size_t> train_terrains{};
  /// Train and validate without the motions that failed for these reasons (failure numbers of
  /// the dataset's failure_reasons; see without_failures).
  std::vector<int> left_out_failures{};
  /// Where to save a TrainingCheckpoint after every epoch (none if empty); if the file exists,
  /// training resumes from it, and gives what the uninterrupted run would have given.
  std::filesystem::path checkpoint{};
};

/// The network's loss (with the given weight of the regression) and success scores on records
/// `ids`, in blocks (no dropout, no change).
template <RobotSetup Setup>
std::pair<double, std::vector<double>> score(typename Setup::Net& net, const TrainingSet<Setup>& set,
                                             std::span<const std::size_t> ids, int threads,
                                             double regression_weight = training_defaults<Setup>().regression_weight) {
  nn::Trainer<typename Setup::Net> evaluator(net, {}, threads, 0, regression_weight);
  std::vector<float> patches;
  std::vector<nn::TrainingSample<typename Setup::Net>> samples;
  typename Setup::Net::Workspace ws;
  std::vector<double> scores;
  double loss = 0;
  constexpr std::size_t block = 1024;
  for (std::size_t start = 0; start < ids.size(); start += block) {
    const auto part = ids.subspan(start, std::min(block, ids.size() - start));
    set.samples(part, patches, samples);
    loss += evaluator.evaluate(samples).total() * double(part.size());
    for (const auto& s : samples) scores.push_back(double(net.evaluate(s.patch, s.motion, ws).success));
  }
  return {ids.empty() ? 0.0 : loss / double(ids.size()), scores};
}

/// Sets the regression output's bias to the mean label of records `ids`, so that training
/// starts from the best constant prediction instead of spending its first epochs moving a
/// bias by Adam's small steps (durations average 4 s).
template <RobotSetup Setup>
void start_regression_at_mean(typename Setup::Net& net, const TrainingSet<Setup>& set, std::span<const std::size_t> ids) {
  double sum = 0;
  std::size_t n = 0;
  for (const std::size_t i : ids) {
    const MotionRecord& r = set.dataset().motions[i % set.dataset().motions.size()];  // mirrored copies too
    if (has_regression<Setup>(r)) sum += r.regression, ++n;
  }
  if (n > 0) net.parameters().back() = float(sum / double(n));  // the last bias: the regression output's
}

/// A fingerprint of a dataset's motions and terrains (FNV-1a over their values), so that a
/// checkpoint is not resumed on other data of the same size.
inline std::string motions_hash(const Dataset& d) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto mix_bits = [&](std::uint64_t bits) {
    for (int b = 0; b < 64; b += 8) h = (h ^ ((bits >> b) & 0xff)) * 0x100000001b3ull;
  };
  const auto mix = [&](double v) { mix_bits(std::bit_cast<std::uint64_t>(v)); };
  for (const MotionRecord& r : d.motions) {
    for (const double v : {double(r.terrain), r.x, r.y, r.theta, double(r.success), r.regression, double(r.failure)}) mix(v);
    for (const double v : r.motion) mix(v);
  }
  for (const TerrainRef& t : d.manifest.terrains) {
    for (const double v : {double(t.generator == "family"), double(t.family.family), t.family.size, double(t.family.cells),
                           t.family.max_height, double(t.split)}) {
      mix(v);
    }
    mix_bits(t.family.seed), mix_bits(t.obstacles.seed);
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

/// Whether an epoch's validation loss betters the best so far (a NaN never does): the one rule
/// of early stopping and of the learning-rate schedule.
inline bool improves(double validation_loss, double best) { return validation_loss < best; }

/// The learning rate of the epoch after `reports`: the initial one, decayed once for every
/// epoch so far whose validation loss was not the best yet. A function of the reports alone, so
/// a resumed run recomputes it from its checkpoint.
inline double scheduled_learning_rate(const FitOptions& o, std::span<const EpochReport> reports) {
  double rate = o.learning_rate;
  double best = std::numeric_limits<double>::infinity();
  for (const EpochReport& r : reports) {
    if (improves(r.validation_loss, best)) {
      best = r.validation_loss;
    } else {
      rate *= o.learning_rate_decay;
    }
  }
  return rate;
}

/// The records of `ids` (records of d, not mirrored copies) that lie on the first `count` of the
/// terrains they lie on, in the manifest's order. \throws lmp::Error if they lie on fewer
/// terrains, or count is 0.
inline std::vector<std::size_t> first_terrains(const Dataset& d, std::vector<std::size_t> ids, std::size_t count) {
  std::vector<bool> used(d.manifest.terrains.size(), false);
  for (const std::size_t i : ids) used.at(d.motions.at(i).terrain) = true;
  const auto available = std::size_t(std::count(used.begin(), used.end(), true));
  if (count < 1 || count > available) {
    throw Error("training: asked for the first " + std::to_string(count) + " training terrains, the dataset's records lie on " +
                std::to_string(available));
  }
  std::vector<bool> kept(used.size(), false);
  for (std::size_t t = 0, taken = 0; taken < count; ++t) {
    if (used[t]) kept[t] = true, ++taken;
  }
  std::erase_if(ids, [&](std::size_t i) { return !kept[d.motions[i].terrain]; });
  return ids;
}

/// Failure numbers by the dataset's names, "a,b" ("none" for no number), as weight files and
/// checkpoints record them. \throws lmp::Error for 0 (success) or a number the dataset does not name.
inline std::string failure_list(const Dataset& d, std::span<const int> reasons) {
  const auto& names = d.manifest.failure_reasons;
  std::string text;
  for (const int r : reasons) {
    if (r < 1 || std::size_t(r) >= names.size()) throw Error("training: " + std::to_string(r) + " is not a failure reason of the dataset");
    text += (text.empty() ? "" : ",") + names[std::size_t(r)];
  }
  return text.empty() ? "none" : text;
}

/// The records of `ids` (records of d, not mirrored copies) whose failure is none of `reasons`
/// (failure numbers). A rover motion that drove off the simulated terrain (off_map) failed
/// where the terrain ends, not because of it; plans keep inside the map, so training and
/// evaluation may leave such motions out.
inline std::vector<std::size_t> without_failures(const Dataset& d, std::vector<std::size_t> ids, std::span<const int> reasons) {
  std::erase_if(ids, [&](std::size_t i) { return std::ranges::find(reasons, d.motions[i].failure) != reasons.end(); });
  return ids;
}

/// "failures" or "successes" if records `ids` all are, else nullptr: an AUC needs both.
inline const char* one_outcome(const Dataset& d, std::span<const std::size_t> ids) {
  const auto succeeded = std::size_t(std::ranges::count_if(ids, [&](std::size_t i) { return d.motions[i].success; }));
  return succeeded == 0 ? "failures" : succeeded == ids.size() ? "successes" : nullptr;
}

/// The records fit() trains and validates on (before the mirrored copies): those of the train
/// and validation terrains less the left-out failures, of the first `train_terrains` training
/// terrains. \throws lmp::Error if either is empty, or the validation motions have one outcome
/// only (their AUC needs both).
template <RobotSetup Setup>
std::pair<std::vector<std::size_t>, std::vector<std::size_t>> training_ids(const TrainingSet<Setup>& set, const FitOptions& o) {
  const Dataset& d = set.dataset();
  const std::string left_out =
      o.left_out_failures.empty() ? "" : " (" + failure_list(d, o.left_out_failures) + " left out)";
  auto train = without_failures(d, set.split(Split::train), o.left_out_failures);
  const auto validation = without_failures(d, set.split(Split::validation), o.left_out_failures);
  if (train.empty() || validation.empty()) throw Error("training: the dataset needs train and validation motions" + left_out);
  if (const char* all = one_outcome(d, validation)) {
    throw Error("training: the validation motions" + left_out + " are all " + all + ": their AUC needs both");
  }
  if (o.train_terrains) train = first_terrains(d, std::move(train), *o.train_terrains);
  return {std::move(train), validation};
}

/// Trains `net` from He initialisation on the training terrains with Adam, shuffling every
/// epoch, and keeps the parameters of the epoch with the lowest validation loss (early stopping
/// after `patience` epochs without improvement). Deterministic for a seed and thread count.
/// The network's motion scale becomes the setup's `training_motion_scale`, if it has one.
/// `on_batch(done, total)` and `on_epoch(report)` report progress (on_epoch once the epoch's
/// checkpoint is written). \throws lmp::Error for bad options, or a checkpoint of other options.
template <RobotSetup Setup>
std::vector<EpochReport> fit(typename Setup::Net& net, const TrainingSet<Setup>& set, const FitOptions& o,
                             const std::function<void(std::size_t, std::size_t)>& on_batch,
                             const std::function<void(const EpochReport&)>& on_epoch) {
  if (o.epochs < 1 || o.batch < 1 || !(o.learning_rate > 0) || o.threads < 1 || o.patience < 1) {
    throw Error("training: epochs, batch, learning rate, threads and patience must be positive");
  }
  if (!(o.learning_rate_decay > 0 && o.learning_rate_decay <= 1)) {
    throw Error("training: the learning-rate decay must be in (0, 1]");
  }
  const double regression_weight = o.regression_weight.value_or(training_defaults<Setup>().regression_weight);
  if (!(regression_weight >= 0) || !std::isfinite(regression_weight)) {
    throw Error("training: the regression weight must be finite and not negative");
  }
  auto selected = training_ids(set, o);  // not a structured binding: the shuffle captures it (clang 14)
  auto& train = selected.first;
  const auto& validation = selected.second;

  nn::initialise(net, o.seed);
  if constexpr (requires { Setup::training_motion_scale; }) {  // inputs of order 1 train better
    typename Setup::Net::Motion scale;
    for (int k = 0; k < scale.size(); ++k) scale[k] = typename Setup::Net::Scalar(Setup::training_motion_scale[std::size_t(k)]);
    net.set_motion_scale(scale);
  }
  start_regression_at_mean(net, set, train);
  if constexpr (Setup::mirror_symmetric) {
    if (o.mirror.value_or(true)) {
      const auto copies = set.mirrored(train);
      train.insert(train.end(), copies.begin(), copies.end());
    }
  } else if (o.mirror.value_or(false)) {
    throw Error("training: " + std::string(Setup::name) + " is not mirror-symmetric; it cannot train on mirrored motions");
  }
  nn::Trainer<typename Setup::Net> trainer(net, {.learning_rate = o.learning_rate}, o.threads, o.seed,
                                           regression_weight);
  Rng rng(o.seed ^ 0x5eed);
  const auto shuffle = [&] {  // Fisher-Yates, in place: each epoch permutes the last one's order
    for (std::size_t i = train.size(); i > 1; --i) std::swap(train[i - 1], train[uniform_index(rng, i)]);
  };
  std::vector<float> patches;
  std::vector<nn::TrainingSample<typename Setup::Net>> batch;
  TrainingCheckpoint state;
  state.best.assign(net.parameters().begin(), net.parameters().end());
  // What a resumed run must share with the interrupted one to take the same steps (the most
  // epochs and the patience may differ: they only say when to stop).
  const auto exact = [](double x) {  // 17 digits: the double back exactly
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", x);
    return std::string(text);
  };
  const std::map<std::string, std::string> options{
      {"setup", std::string(Setup::name)},         {"network", std::string(Setup::Net::Arch::name)},
      {"batch", std::to_string(o.batch)},          {"learning_rate", exact(o.learning_rate)},
      {"seed", std::to_string(o.seed)},            {"threads", std::to_string(o.threads)},
      {"regression_weight", exact(regression_weight)}, {"training_motions", std::to_string(train.size())},
      {"motions_hash", motions_hash(set.dataset())}, {"learning_rate_decay", exact(o.learning_rate_decay)},
      {"train_terrains", o.train_terrains ? std::to_string(*o.train_terrains) : "all"},
      {"left_out_failures", failure_list(set.dataset(), o.left_out_failures)}};
  if (!o.checkpoint.empty() && std::filesystem::exists(o.checkpoint)) {
    TrainingCheckpoint saved;
    try {
      saved = read_checkpoint(o.checkpoint);
    } catch (const Error& e) {
      throw Error(std::string(e.what()) + " (delete it to start the training again)");
    }
    saved.options.try_emplace("learning_rate_decay", exact(1));  // written before the decay existed
    saved.options.try_emplace("train_terrains", "all");  // written before train_terrains existed
    saved.options.try_emplace("left_out_failures", "none");  // before motions could be left out
    for (const auto& [key, value] : options) {
      const auto it = saved.options.find(key);
      const std::string was = it == saved.options.end() ? "none" : it->second;
      if (was != value) {
        throw Error(o.checkpoint.string() + " was written by a run with " + key + " " + was + ", this one has " + value +
                    ": resume with the same options and data, or delete it to start again");
      }
    }
    if (saved.parameters.size() != Setup::Net::parameter_count) {
      throw Error(o.checkpoint.string() + " holds " + std::to_string(saved.parameters.size()) + " parameters, " +
                  std::string(Setup::Net::Arch::name) + " has " + std::to_string(Setup::Net::parameter_count));
    }
    std::copy(saved.parameters.begin(), saved.parameters.end(), net.parameters().begin());
    trainer.restore(std::move(saved.optimiser));
    for (std::size_t e = 0; e < saved.reports.size(); ++e) shuffle();  // the order the next epoch starts from
    state = std::move(saved);
  }
  state.options = options;
  for (int epoch = int(state.reports.size()) + 1; epoch <= o.epochs && state.since_best < o.patience; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    trainer.set_learning_rate(scheduled_learning_rate(o, state.reports));
    shuffle();
    double loss = 0;
    for (std::size_t start = 0; start < train.size(); start += o.batch) {
      const auto ids = std::span<const std::size_t>(train).subspan(start, std::min(o.batch, train.size() - start));
      set.samples(ids, patches, batch);
      loss += trainer.step(batch).total() * double(ids.size());
      if (on_batch) on_batch(start + ids.size(), train.size());
    }
    const auto [validation_loss, scores] = score<Setup>(net, set, validation, o.threads, regression_weight);
    std::vector<bool> labels;
    for (const std::size_t i : validation) labels.push_back(set.dataset().motions[i].success);
    const EpochReport r{epoch, loss / double(train.size()), validation_loss, roc_auc(scores, labels),
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
    state.reports.push_back(r);
    if (improves(r.validation_loss, state.best_loss)) {
      state.best_loss = r.validation_loss;
      std::copy(net.parameters().begin(), net.parameters().end(), state.best.begin());
      state.since_best = 0;
    } else {
      ++state.since_best;
    }
    if (!o.checkpoint.empty()) {
      state.parameters.assign(net.parameters().begin(), net.parameters().end());
      state.optimiser = trainer.state();
      write_checkpoint(o.checkpoint, state);
    }
    if (on_epoch) on_epoch(r);
  }
  std::copy(state.best.begin(), state.best.end(), net.parameters().begin());
  return state.reports;
}

}  // namespace lmp::data
