// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <algorithm>
#include <memory>

#include <lmp/data/training_set.hpp>

TEST_CASE("training set: patches cut at the records' poses; a mirrored copy flips the patch and the target") {
  lmp::data::Dataset d;
  d.manifest = {.setup = "rover", .seed = 1, .motions = 2, .motions_per_chunk = 2};
  lmp::data::TerrainRef ref{.generator = "family", .split = lmp::data::Split::train};
  ref.family = {.family = lmp::TerrainFamily::bumps, .size = 5, .cells = 250, .max_height = 0.4, .seed = 7};
  d.manifest.terrains = {ref};
  d.motions = {{0, 2.0, 2.5, 0.7, {0.3, 0.2}, true, 3.5, lmp::data::Failure::none},
               {0, 3.1, 1.9, -2.0, {0.1, -0.4}, false, 0.0, lmp::data::Failure::stuck}};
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
  constexpr int s = lmp::RoverSetup::Net::patch_size;
  const auto terrain = ref.make();
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& r = d.motions[k];
    lmp::Patch<s> expected;  // an independent cut at the record's pose
    lmp::extract_patch<s>(terrain, {r.x, r.y}, r.theta, lmp::RoverSetup::geometry, expected);
    const auto& plain = samples[k];
    const auto& flipped = samples[k + 2];
    for (int i = 0; i < s; ++i) {
      for (int j = 0; j < s; ++j) {
        REQUIRE(plain.patch[i * s + j] == expected(i, j));
        REQUIRE(flipped.patch[i * s + j] == expected(i, s - 1 - j));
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

TEST_CASE("training set: fit() trains a rover network on original and mirrored motions, deterministically") {
  lmp::data::Dataset d;
  d.manifest = {.setup = "rover", .seed = 1, .motions = 40, .motions_per_chunk = 40};
  for (const auto split : {lmp::data::Split::train, lmp::data::Split::validation}) {
    lmp::data::TerrainRef ref{.generator = "family", .split = split};
    ref.family = {.family = lmp::TerrainFamily::steps, .size = 4, .cells = 200, .max_height = 0.2, .seed = 3 + std::uint64_t(split)};
    d.manifest.terrains.push_back(ref);
  }
  lmp::Rng rng(2);
  for (int i = 0; i < 40; ++i) {
    const bool success = i % 3 != 0;
    d.motions.push_back({std::uint32_t(i % 2), lmp::uniform(rng, 1, 3), lmp::uniform(rng, 1, 3), lmp::uniform(rng, -3, 3),
                         {0.3, 0.1}, success, success ? lmp::uniform(rng, 2, 6) : 0.0,
                         success ? lmp::data::Failure::none : lmp::data::Failure::stuck});
  }
  const lmp::data::TrainingSet<lmp::RoverSetup> set(d);
  const auto train = [&] {
    auto net = std::make_unique<lmp::RoverSetup::Net>();
    std::size_t batches = 0, total = 0;
    lmp::data::FitOptions options;
    options.epochs = 1, options.batch = 8, options.threads = 2;
    const auto reports = lmp::data::fit<lmp::RoverSetup>(
        *net, set, options, [&](std::size_t, std::size_t n) { ++batches, total = n; }, {});
    CHECK(reports.size() == 1);
    CHECK(total == 40);  // 20 training motions and their mirror images
    CHECK(batches == 5);
    return net;
  };
  const auto a = train(), b = train();
  CHECK(std::equal(a->parameters().begin(), a->parameters().end(), b->parameters().begin()));
}
