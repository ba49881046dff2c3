// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <vector>

#include <lmp/eval/metrics.hpp>
#include <lmp/nn/adam.hpp>
#include <lmp/nn/architectures.hpp>
#include <lmp/nn/initialise.hpp>
#include <lmp/nn/training.hpp>

#include "fixtures/finite_difference.hpp"

namespace nn = lmp::nn;

namespace {

/// A synthetic local-motion task for the Thymio network: an 8 x 8 px box on a flat 80 x 80
/// patch; a motion forward (v > 0) fails if the box is ahead of the robot (upper half of the
/// patch), backward if it is behind. The regression label is the distance, |v| scaled by the
/// share of the second before the box would be hit. Only a net that combines the patch with
/// the motion can score well.
template <class T>
struct SyntheticTask {
  std::vector<std::vector<T>> patches;
  std::vector<nn::TrainingSample<nn::DiffDriveNet<T>>> samples;

  SyntheticTask(std::size_t n, std::uint64_t seed) {
    lmp::Rng rng(seed);
    patches.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      std::vector<T>& p = patches[k];
      p.assign(80 * 80, T(0));
      const int row = int(lmp::uniform_index(rng, 72)), col = int(lmp::uniform_index(rng, 72));
      for (int i = row; i < row + 8; ++i) {
        for (int j = col; j < col + 8; ++j) p[std::size_t(i * 80 + j)] = T(0.1);
      }
      const bool forward = lmp::uniform01(rng) < 0.5;
      const T v = forward ? T(0.08) : T(-0.08), omega = T(lmp::uniform(rng, -0.5, 0.5));
      const bool ahead = row + 4 < 40;
      const bool success = forward != ahead;
      samples.push_back({p.data(), {v, omega}, success, true, success ? T(0.08) : T(0.04)});
    }
  }
};

template <class Net>
double auc(const Net& net, const std::vector<nn::TrainingSample<Net>>& samples) {
  typename Net::Workspace ws;
  std::vector<double> scores;
  std::vector<bool> labels;
  for (const auto& s : samples) {
    scores.push_back(double(net.evaluate(s.patch, s.motion, ws).success));
    labels.push_back(s.success);
  }
  return lmp::roc_auc(scores, labels);
}

}  // namespace

TEST_CASE("adam: the first step moves every parameter by the learning rate against its gradient") {
  nn::Adam adam(3, {.learning_rate = 0.01});
  std::vector<double> p{1, 2, 3};
  const std::vector<double> g{0.5, -2, 1e-3};
  adam.step<double>(p, g);
  CHECK(p[0] == doctest::Approx(1 - 0.01));
  CHECK(p[1] == doctest::Approx(2 + 0.01));
  CHECK(p[2] == doctest::Approx(3 - 0.01 * 1e-3 / (1e-3 + 1e-8)));
  // Second step with the same gradient: m_hat = g and v_hat = g^2 again, the same move.
  adam.step<double>(p, g);
  CHECK(p[0] == doctest::Approx(1 - 0.02));
}

TEST_CASE("training loss: its gradient matches central finite differences (double)") {
  using Net = nn::DiffDriveNet<double>;
  SyntheticTask<double> task(6, 1);
  task.samples[2].has_regression = false;  // a failed motion without a label
  Net net;
  lmp::nn::initialise(net, 2);
  for (const double weight : {1.0, 0.25}) {  // the paper's 1:1, and the rover's weight of durations
    CAPTURE(weight);
    nn::Trainer<Net> trainer(net, {}, 2, 0, weight);
    trainer.loss_and_gradient(task.samples, false);
    const std::vector<double> gradient(trainer.gradient().begin(), trainer.gradient().end());
    lmp::Rng rng(3);
    const auto loss = [&] { return trainer.evaluate(task.samples).total(); };
    const auto terms = trainer.evaluate(task.samples);
    CHECK(terms.total() == doctest::Approx(terms.cross_entropy + weight * terms.squared_error));
    for (int k = 0; k < 60; ++k) {
      const std::size_t i = lmp::uniform_index(rng, Net::parameter_count);
      CAPTURE(i);
      const double numeric = lmp::test::central_difference(net.parameters()[i], loss);
      CHECK(gradient[i] == doctest::Approx(numeric).epsilon(1e-5).scale(1e-3));
    }
  }
  CHECK_THROWS_AS(nn::Trainer<Net>(net, {}, 1, 0, -1.0), lmp::Error);
  CHECK_THROWS_AS(nn::Trainer<Net>(net, {}, 1, 0, std::nan("")), lmp::Error);
}

TEST_CASE("training: the Thymio network learns a synthetic task to AUC >= 0.95, deterministically") {
  using Net = nn::DiffDriveNet<float>;
  SyntheticTask<float> train(2000, 4), test(500, 5);
  auto run = [&](int threads) {
    auto net = std::make_unique<Net>();
    lmp::nn::initialise(*net, 6);
    nn::Trainer<Net> trainer(*net, {}, threads, 7);
    const double before = trainer.evaluate(test.samples).total();
    for (int epoch = 0; epoch < 8; ++epoch) {
      for (std::size_t start = 0; start < train.samples.size(); start += 32) {
        const std::size_t n = std::min<std::size_t>(32, train.samples.size() - start);
        trainer.step(std::span(train.samples).subspan(start, n));
      }
    }
    const double after = trainer.evaluate(test.samples).total();
    CHECK(after < 0.5 * before);
    return net;
  };
  const auto net = run(2);
  const double test_auc = auc(*net, test.samples);
  MESSAGE("synthetic task: held-out AUC " << test_auc);
  CHECK(test_auc >= 0.95);
  // The same seed and thread count give the same weights.
  const auto again = run(2);
  CHECK(std::equal(net->parameters().begin(), net->parameters().end(), again->parameters().begin()));
}
