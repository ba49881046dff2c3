// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <lmp/data/training_checkpoint.hpp>
#include <lmp/data/training_set.hpp>
#include <lmp/robots/diffdrive.hpp>
#include <lmp/robots/rover.hpp>

#include "fixtures/patch_oracle.hpp"
#include "fixtures/temp_dir.hpp"

TEST_CASE("training set: patches cut at the records' poses; a mirrored copy flips the patch and the target") {
  lmp::data::Dataset d;
  d.manifest = lmp::data::Manifest::of<lmp::RoverSetup>();
  d.manifest.motions = d.manifest.motions_per_chunk = 2;
  lmp::data::TerrainRef ref{.generator = "family", .split = lmp::data::Split::train};
  ref.family = {.family = lmp::TerrainFamily::bumps, .size = 5, .cells = 250, .max_height = 0.4, .seed = 7};
  d.manifest.terrains = {ref};
  d.motions = {{0, 2.0, 2.5, 0.7, {0.3, 0.2}, true, 3.5, 0},
               {0, 3.1, 1.9, -2.0, {0.1, -0.4}, false, 0.0, 2}};
  const lmp::data::TrainingSet<lmp::RoverSetup> set(d);
  const std::vector<std::size_t> ids{0, 1};
  const auto mirrored = set.mirrored(ids);
  CHECK(mirrored == std::vector<std::size_t>{2, 3});
  std::vector<std::size_t> all = ids;
  all.insert(all.end(), mirrored.begin(), mirrored.end());
  std::vector<float> patches;
  std::vector<lmp::nn::TrainingSample<lmp::RoverSetup::Net>> samples;
  set.samples(all, patches, samples);
  REQUIRE(samples.size() == 4);
  // The rover's patches (FACTS: 100 x 100 at 2 cm, relative to the height under the robot),
  // from the README's formula, not from lmp's extraction or the setup's constants.
  constexpr int s = 100;
  static_assert(lmp::RoverSetup::Net::patch_size == s);
  const auto terrain = ref.make();
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& r = d.motions[k];
    const auto expected = lmp::test::oracle_patch(terrain, {r.x, r.y}, r.theta, s, 0.02, true);
    const auto& plain = samples[k];
    const auto& flipped = samples[k + 2];
    for (int i = 0; i < s; ++i) {
      for (int j = 0; j < s; ++j) {
        REQUIRE(plain.patch[i * s + j] == doctest::Approx(expected[std::size_t(i * s + j)]).epsilon(1e-5).scale(1.0));
        REQUIRE(flipped.patch[i * s + j] == plain.patch[i * s + s - 1 - j]);
      }
    }
    CHECK(plain.motion[0] == float(r.motion[0]));
    CHECK(plain.motion[1] == float(r.motion[1]));
    CHECK(flipped.motion[0] == float(r.motion[0]));
    CHECK(flipped.motion[1] == -float(r.motion[1]));
    CHECK(flipped.success == r.success);
    CHECK(flipped.has_regression == r.success);  // failures carry no duration
    CHECK(flipped.regression == float(r.regression));
  }
}

TEST_CASE("training set: diffdrive patches are raw heights at 0.625 cm around the record's pose") {
  lmp::data::Dataset d;
  d.manifest = lmp::data::Manifest::of<lmp::DiffDriveSetup>();
  d.manifest.motions = d.manifest.motions_per_chunk = 2;
  lmp::data::TerrainRef ref{.generator = "family", .split = lmp::data::Split::train};
  ref.family = {.family = lmp::TerrainFamily::bumps, .size = 2, .cells = 200, .max_height = 0.1, .seed = 4};
  d.manifest.terrains = {ref};
  d.motions = {{0, 0.7, 1.1, 2.5, {0.08, 0.3}, true, 0.08, 0},
               {0, 1.4, 0.6, -0.4, {-0.08, -0.9}, false, 0.02, 1}};
  const lmp::data::TrainingSet<lmp::DiffDriveSetup> set(d);
  std::vector<float> patches;
  std::vector<lmp::nn::TrainingSample<lmp::DiffDriveSetup::Net>> samples;
  const std::vector<std::size_t> ids{0, 1};
  set.samples(ids, patches, samples);
  constexpr int s = 80;  // FACTS: 80 x 80 at 0.625 cm, heights as they are
  static_assert(lmp::DiffDriveSetup::Net::patch_size == s);
  const auto terrain = ref.make();
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& r = d.motions[k];
    const auto expected = lmp::test::oracle_patch(terrain, {r.x, r.y}, r.theta, s, 0.00625, false);
    for (int i = 0; i < s * s; ++i) {
      REQUIRE(samples[k].patch[i] == doctest::Approx(expected[std::size_t(i)]).epsilon(1e-5).scale(1.0));
    }
    CHECK(samples[k].has_regression);  // distances, also up to a contact
    CHECK(samples[k].regression == float(r.regression));
  }
}

namespace {

// A rule the rover's network can only learn through its motion input and which mirroring
// keeps: a motion succeeds when its target lies less than 0.3 m ahead.
lmp::data::Dataset rule_dataset(int motions) {
  lmp::data::Dataset d;
  d.manifest = lmp::data::Manifest::of<lmp::RoverSetup>();
  d.manifest.motions = d.manifest.motions_per_chunk = std::size_t(motions);
  for (const auto split : {lmp::data::Split::train, lmp::data::Split::validation}) {
    lmp::data::TerrainRef ref{.generator = "family", .split = split};
    ref.family = {.family = lmp::TerrainFamily::steps, .size = 4, .cells = 200, .max_height = 0.2, .seed = 3 + std::uint64_t(split)};
    d.manifest.terrains.push_back(ref);
  }
  lmp::Rng rng(2);
  for (int i = 0; i < motions; ++i) {
    const double forward = lmp::uniform(rng, 0.15, 0.45), left = lmp::uniform(rng, -0.2, 0.2);
    const bool success = forward < 0.3;
    d.motions.push_back({std::uint32_t(i % 3 == 0), lmp::uniform(rng, 1, 3), lmp::uniform(rng, 1, 3), lmp::uniform(rng, -3, 3),
                         {forward, left}, success, success ? 10 * forward : 0.0,
                         success ? 0 : 2});
  }
  return d;
}

}  // namespace

TEST_CASE("training set: fit() learns a rule from original and mirrored motions, deterministically") {
  const lmp::data::Dataset d = rule_dataset(240);
  const lmp::data::TrainingSet<lmp::RoverSetup> set(d);
  const auto validation = set.split(lmp::data::Split::validation);
  std::vector<bool> labels;
  for (const std::size_t i : validation) labels.push_back(d.motions[i].success);
  const auto auc_and_loss = [&](lmp::RoverSetup::Net& net) {
    const auto [loss, scores] = lmp::data::score<lmp::RoverSetup>(net, set, validation, 2);
    return std::pair{lmp::roc_auc(scores, labels), loss};
  };
  lmp::data::FitOptions options;
  options.epochs = 2, options.batch = 16, options.threads = 2, options.learning_rate = 3e-3;
  // The untrained network: what fit() starts from (He initialisation with the same seed, the
  // regression output at the training mean).
  auto untrained = std::make_unique<lmp::RoverSetup::Net>();
  lmp::nn::initialise(*untrained, options.seed);
  lmp::data::start_regression_at_mean<lmp::RoverSetup>(*untrained, set, set.split(lmp::data::Split::train));
  const auto [auc0, loss0] = auc_and_loss(*untrained);
  const auto train = [&] {
    auto net = std::make_unique<lmp::RoverSetup::Net>();
    std::size_t batches = 0, total = 0;
    const auto reports = lmp::data::fit<lmp::RoverSetup>(
        *net, set, options, [&](std::size_t, std::size_t n) { ++batches, total = n; }, {});
    CHECK(reports.size() == 2);
    CHECK(total == 2 * set.split(lmp::data::Split::train).size());  // and their mirror images
    return net;
  };
  const auto a = train(), b = train();
  CHECK(std::equal(a->parameters().begin(), a->parameters().end(), b->parameters().begin()));
  const auto [auc, loss] = auc_and_loss(*a);
  MESSAGE("validation AUC " << auc0 << " untrained, " << auc << " trained; loss " << loss0 << " -> " << loss);
  CHECK(auc > 0.9);
  CHECK(auc0 < 0.75);
  CHECK(loss < loss0);
}

TEST_CASE("training set: the learning rate decays once per epoch without a better validation loss") {
  lmp::data::FitOptions o;
  o.learning_rate = 0.01, o.learning_rate_decay = 0.5;
  std::vector<lmp::data::EpochReport> reports;
  const auto epoch = [&](double validation_loss) {
    reports.push_back({.epoch = int(reports.size()) + 1, .validation_loss = validation_loss});
    return lmp::data::scheduled_learning_rate(o, reports);
  };
  CHECK(lmp::data::scheduled_learning_rate(o, reports) == 0.01);
  CHECK(epoch(0.9) == 0.01);    // the first loss is the best so far
  CHECK(epoch(0.8) == 0.01);    // better
  CHECK(epoch(0.85) == 0.005);  // not better than 0.8
  CHECK(epoch(0.8) == 0.0025);  // equal is not better
  CHECK(epoch(0.7) == 0.0025);  // better: kept
  CHECK(epoch(std::numeric_limits<double>::quiet_NaN()) == 0.00125);
  o.learning_rate_decay = 1;
  CHECK(lmp::data::scheduled_learning_rate(o, reports) == 0.01);
}

TEST_CASE("training set: fit() stopped after an epoch and resumed from its checkpoint ends as the uninterrupted run") {
  const lmp::data::Dataset d = rule_dataset(120);
  const lmp::data::TrainingSet<lmp::RoverSetup> set(d);
  const lmp::test::TempDir dir;
  lmp::data::FitOptions options;
  options.epochs = 4, options.batch = 16, options.threads = 2, options.learning_rate = 3e-3, options.patience = 5;
  // With a decay, so that the resumed run must recompute its learning rate from the saved
  // reports: epoch 3 is not better than epoch 2 here, so epoch 4, the only one the resumed run
  // trains, takes half the rate (checked below).
  options.learning_rate_decay = 0.5;
  const auto run = [&](int epochs, const std::filesystem::path& checkpoint) {
    auto net = std::make_unique<lmp::RoverSetup::Net>();
    lmp::data::FitOptions o = options;
    o.epochs = epochs, o.checkpoint = checkpoint;
    const auto reports = lmp::data::fit<lmp::RoverSetup>(*net, set, o, {}, {});
    return std::pair{std::move(net), reports};
  };
  const auto [whole, whole_reports] = run(4, {});
  const std::filesystem::path checkpoint = dir / "model.checkpoint";
  const auto [first, first_reports] = run(3, checkpoint);  // as if stopped after epoch 3
  REQUIRE(std::filesystem::exists(checkpoint));
  CHECK(lmp::data::read_checkpoint(checkpoint).reports.size() == 3);
  const auto [resumed, resumed_reports] = run(4, checkpoint);
  REQUIRE(resumed_reports.size() == 4);
  for (std::size_t e = 0; e < 4; ++e) {
    CHECK(resumed_reports[e].epoch == whole_reports[e].epoch);
    CHECK(resumed_reports[e].train_loss == whole_reports[e].train_loss);
    CHECK(resumed_reports[e].validation_loss == whole_reports[e].validation_loss);
  }
  CHECK(std::equal(whole->parameters().begin(), whole->parameters().end(), resumed->parameters().begin()));
  REQUIRE(whole_reports[2].validation_loss >= whole_reports[1].validation_loss);
  CHECK(lmp::data::scheduled_learning_rate(options, std::span(whole_reports).first(3)) == options.learning_rate / 2);
  // fit() follows the schedule: without the decay, the same run up to epoch 3, another epoch 4.
  options.learning_rate_decay = 1;
  const auto [constant, constant_reports] = run(4, {});
  for (std::size_t e = 0; e < 3; ++e) CHECK(constant_reports[e].validation_loss == whole_reports[e].validation_loss);
  CHECK(constant_reports[3].validation_loss != whole_reports[3].validation_loss);
  // A checkpoint of one decay is refused by a run with another.
  CHECK_THROWS_WITH_AS(run(4, checkpoint), doctest::Contains("with learning_rate_decay 0.5, this one has 1"), lmp::Error);
  options.learning_rate_decay = 0.5;
  // The resumed run did train: its weights are not those of epoch 3.
  CHECK(!std::equal(first->parameters().begin(), first->parameters().end(), resumed->parameters().begin()));
  // Other options refuse the checkpoint, naming the one that differs.
  options.batch = 32;
  CHECK_THROWS_WITH_AS(run(3, checkpoint), doctest::Contains("with batch 16, this one has 32"), lmp::Error);
  options.batch = 16;
  lmp::test::write_bytes(checkpoint, "not a checkpoint");
  CHECK_THROWS_WITH_AS(run(3, checkpoint), doctest::Contains("delete it to start the training again"), lmp::Error);
}

TEST_CASE("training checkpoint: the bytes round-trip exactly; malformed ones raise lmp::Error") {
  lmp::data::TrainingCheckpoint c;
  c.reports = {{1, 0.7, 0.65, 0.81, 2.5}, {2, 0.1 + 0.2, 1.0 / 3.0, 0.9, 2.25}, {3, NAN, NAN, 0.5, 1.0}};
  c.parameters = {1.5f, -2.0f, 3.0e-8f};
  c.best = {1.0f, 0.0f, -0.0f};
  c.since_best = 1;
  c.optimiser = {{0.1, 1e-300, -2.0}, {1.0 / 7.0, 0.0, 5e-324}, 17};
  c.options = {{"batch", "64"}, {"seed", "3"}};
  for (const double best_loss : {1.0 / 3.0, std::numeric_limits<double>::infinity()}) {
    c.best_loss = best_loss;
    const std::string bytes = lmp::data::encode_checkpoint(c);
    const auto back = lmp::data::parse_checkpoint({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "c");
    CHECK(back.best_loss == best_loss);
    REQUIRE(back.reports.size() == 3);
    CHECK(back.reports[1].train_loss == 0.1 + 0.2);
    CHECK(std::isnan(back.reports[2].validation_loss));  // a loss that was not finite stays so
    CHECK(back.reports[1].validation_loss == 1.0 / 3.0);
    CHECK(back.parameters == c.parameters);
    CHECK(back.best == c.best);
    CHECK(back.optimiser.m == c.optimiser.m);
    CHECK(back.optimiser.v == c.optimiser.v);
    CHECK(back.optimiser.steps == 17);
    CHECK(back.since_best == 1);
    CHECK(back.options == c.options);
  }
  const auto parse = [](const std::string& bytes) {
    return lmp::data::parse_checkpoint({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "bad.checkpoint");
  };
  const std::string good = lmp::data::encode_checkpoint(c);
  CHECK_THROWS_WITH_AS(parse(good.substr(0, good.size() - 3)), doctest::Contains("bad.checkpoint"), lmp::Error);
  c.best.pop_back();
  CHECK_THROWS_WITH_AS(parse(lmp::data::encode_checkpoint(c)), doctest::Contains("tensors of different lengths"), lmp::Error);
  c.best.push_back(0.0f);
  c.reports[1].epoch = 5;
  CHECK_THROWS_WITH_AS(parse(lmp::data::encode_checkpoint(c)), doctest::Contains("not epochs 1, 2"), lmp::Error);
  c.reports[1].epoch = 2;
  c.since_best = 4;
  CHECK_THROWS_WITH_AS(parse(lmp::data::encode_checkpoint(c)), doctest::Contains("out of range"), lmp::Error);
  // A weight file is not a checkpoint.
  const std::vector<float> values{1.0f};
  const std::vector<lmp::nn::FloatTensor> tensors{{"w", {1}, values}};
  CHECK_THROWS_WITH_AS(parse(lmp::nn::encode_safetensors(tensors, {})), doctest::Contains("no tensor 'parameters'"), lmp::Error);
}

TEST_CASE("training set: first_terrains keeps the records of the first terrains their records use") {
  lmp::data::Dataset d;
  d.manifest = lmp::data::Manifest::of<lmp::RoverSetup>();
  d.manifest.terrains.resize(5);  // terrain 1 holds no record of ids: it is not counted
  d.motions.resize(9);
  const std::vector<std::uint32_t> terrain_of{4, 0, 2, 0, 3, 2, 4, 1, 0};
  for (std::size_t i = 0; i < d.motions.size(); ++i) d.motions[i].terrain = terrain_of[i];
  const std::vector<std::size_t> ids{0, 1, 2, 3, 4, 5, 6, 8};  // not 7, the one on terrain 1
  // By hand: the terrains used are 0, 2, 3, 4; the first two are 0 and 2.
  CHECK(lmp::data::first_terrains(d, ids, 2) == std::vector<std::size_t>{1, 2, 3, 5, 8});
  CHECK(lmp::data::first_terrains(d, ids, 1) == std::vector<std::size_t>{1, 3, 8});
  CHECK(lmp::data::first_terrains(d, ids, 4) == ids);
  CHECK_THROWS_WITH_AS((void)lmp::data::first_terrains(d, ids, 5), "training: asked for the first 5 training terrains, the dataset's records lie on 4",
                       lmp::Error);
  CHECK_THROWS_AS((void)lmp::data::first_terrains(d, ids, 0), lmp::Error);
}

TEST_CASE("training set: without_failures leaves out the records that failed for the reasons given") {
  lmp::data::Dataset d;
  d.manifest = lmp::data::Manifest::of<lmp::RoverSetup>();
  d.manifest.terrains.resize(1);
  const std::vector<int> failure_of{0, 5, 2, 5, 0, 4, 5, 2};  // none, off_map, stuck, off_map, ...
  d.motions.resize(failure_of.size());
  for (std::size_t i = 0; i < d.motions.size(); ++i) d.motions[i].failure = failure_of[i], d.motions[i].success = failure_of[i] == 0;
  const std::vector<std::size_t> ids{0, 1, 2, 3, 4, 5, 7};  // not 6
  CHECK(lmp::data::without_failures(d, ids, std::vector<int>{5}) == std::vector<std::size_t>{0, 2, 4, 5, 7});
  CHECK(lmp::data::without_failures(d, ids, std::vector<int>{2, 5}) == std::vector<std::size_t>{0, 4, 5});
  CHECK(lmp::data::without_failures(d, ids, std::vector<int>{}) == ids);
  CHECK(lmp::data::failure_list(d, std::vector<int>{2, 5}) == "stuck,off_map");
  CHECK(lmp::data::failure_list(d, std::vector<int>{}) == "none");
  CHECK_THROWS_WITH_AS((void)lmp::data::failure_list(d, std::vector<int>{6}), "training: 6 is not a failure reason of the dataset", lmp::Error);
}

TEST_CASE("training set: fit() without off_map failures trains on the rest, and its checkpoint says so") {
  lmp::data::Dataset d = rule_dataset(120);
  std::size_t kept = 0, validation_left_out = 0;
  for (std::size_t i = 0; i < d.motions.size(); ++i) {
    auto& r = d.motions[i];
    if (!r.success && i % 2 == 0) r.failure = 5;  // off_map, on both terrains
    const auto split = d.manifest.terrains[r.terrain].split;
    kept += split == lmp::data::Split::train && r.failure != 5;
    validation_left_out += split == lmp::data::Split::validation && r.failure == 5;
  }
  REQUIRE(validation_left_out > 0);
  REQUIRE(kept < 80);  // some training motions are left out
  const lmp::data::TrainingSet<lmp::RoverSetup> set(d);
  const lmp::test::TempDir dir;
  lmp::data::FitOptions o;
  o.epochs = 1, o.batch = 16, o.threads = 2, o.left_out_failures = {5}, o.checkpoint = dir / "model.checkpoint";
  std::size_t total = 0;
  auto net = std::make_unique<lmp::RoverSetup::Net>();
  const auto reports =
      lmp::data::fit<lmp::RoverSetup>(*net, set, o, [&](std::size_t, std::size_t t) { total = t; }, [](const auto&) {});
  CHECK(total == 2 * kept);  // with the mirrored copies
  // Validated without them too: the epoch's validation loss is the network's on the rest.
  std::vector<std::size_t> validation;
  for (const std::size_t i : set.split(lmp::data::Split::validation)) {
    if (d.motions[i].failure != 5) validation.push_back(i);
  }
  REQUIRE(reports.size() == 1);
  CHECK(reports[0].validation_loss == doctest::Approx(lmp::data::score<lmp::RoverSetup>(*net, set, validation, 1).first).epsilon(1e-6));
  CHECK(reports[0].validation_loss != doctest::Approx(lmp::data::score<lmp::RoverSetup>(*net, set, set.split(lmp::data::Split::validation), 1).first).epsilon(1e-3));
  const auto saved = lmp::data::read_checkpoint(o.checkpoint);
  CHECK(saved.options.at("left_out_failures") == "off_map");
  CHECK(saved.options.at("training_motions") == std::to_string(2 * kept));
  // Resuming without leaving them out is another run.
  o.left_out_failures.clear();
  CHECK_THROWS_WITH_AS((void)lmp::data::fit<lmp::RoverSetup>(*net, set, o, [](auto, auto) {}, [](const auto&) {}),
                       doctest::Contains("with left_out_failures off_map, this one has none"), lmp::Error);
  o.left_out_failures = {0};  // "none" is success, not a reason
  CHECK_THROWS_WITH_AS((void)lmp::data::fit<lmp::RoverSetup>(*net, set, o, [](auto, auto) {}, [](const auto&) {}),
                       "training: 0 is not a failure reason of the dataset", lmp::Error);
  o.left_out_failures = {2, 5};  // every failure: before any epoch, not after one
  CHECK_THROWS_WITH_AS((void)lmp::data::training_ids(set, o),
                       "training: the validation motions (stuck,off_map left out) are all successes: their AUC needs both", lmp::Error);
}

TEST_CASE("training set: fit() on the first training terrain trains on its motions, and its checkpoint says so") {
  lmp::data::Dataset d = rule_dataset(120);
  d.manifest.terrains.push_back(d.manifest.terrains[0]);  // a second training terrain: terrain 2
  std::size_t on_first = 0;
  for (std::size_t i = 0; i < d.motions.size(); ++i) {
    if (d.motions[i].terrain == 0 && i % 2 == 0) d.motions[i].terrain = 2;
    on_first += d.motions[i].terrain == 0;
  }
  const lmp::data::TrainingSet<lmp::RoverSetup> set(d);
  const lmp::test::TempDir dir;
  lmp::data::FitOptions o;
  o.epochs = 1, o.batch = 16, o.threads = 2, o.train_terrains = 1, o.checkpoint = dir / "model.checkpoint";
  std::size_t total = 0;
  auto net = std::make_unique<lmp::RoverSetup::Net>();
  (void)lmp::data::fit<lmp::RoverSetup>(*net, set, o, [&](std::size_t, std::size_t n) { total = n; }, {});
  REQUIRE(on_first > 0);
  CHECK(total == 2 * on_first);  // terrain 0's motions and their mirror images, none of terrain 2's
  o.train_terrains.reset();
  CHECK_THROWS_WITH_AS((void)lmp::data::fit<lmp::RoverSetup>(*net, set, o, {}, {}),
                       doctest::Contains("with train_terrains 1, this one has all"), lmp::Error);
}
