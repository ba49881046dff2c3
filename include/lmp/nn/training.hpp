// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/nn/adam.hpp>
#include <lmp/nn/local_motion_net.hpp>
#include <lmp/parallel.hpp>
#include <lmp/random.hpp>

namespace lmp::nn {

/// One labelled motion for training: its patch (patch_size^2 values), motion vector, outcome,
/// and regression label (duration or distance), which failed motions usually lack.
template <class Net>
struct TrainingSample {
  const typename Net::Scalar* patch;
  typename Net::Motion motion;
  bool success;
  bool has_regression;
  typename Net::Scalar regression;
};

/// The loss over a batch of N samples, of which M have a regression label:
///   (1/N) sum cross-entropy(logits, success ? 0 : 1) + w (1/M) sum over labelled (y_hat - y)^2,
/// cross-entropy on the two-way softmax plus the masked mean squared error (Guzzi et al. 2020:
/// w = 1; failed motions carry no duration). A label measured in large units (durations of
/// several seconds) needs a smaller w, or its error swamps the classification.
struct LossTerms {
  double cross_entropy = 0;  ///< mean over the batch
  double squared_error = 0;  ///< mean over the labelled samples (0 if none)
  double regression_weight = 1;
  [[nodiscard]] double total() const { return cross_entropy + regression_weight * squared_error; }
};

/// Trains a local-motion network with Adam on mini-batches, data-parallel over threads.
///
/// Each thread takes a fixed contiguous share of the batch; every sample's dropout masks come
/// from its own seed (trainer seed, step, index in the batch), and the threads' gradients are
/// summed in thread order, so a seed and a thread count give the same weights every run.
template <class Net>
class Trainer {
 public:
  using T = typename Net::Scalar;
  using Sample = TrainingSample<Net>;

  Trainer(Net& net, AdamParams adam = {}, int threads = 1, std::uint64_t seed = 0, double regression_weight = 1)
      : net_(net), adam_(Net::parameter_count, adam), seed_(seed), regression_weight_(regression_weight) {
    if (threads < 1) throw Error("Trainer: the thread count must be at least 1");
    if (!(regression_weight >= 0) || !std::isfinite(regression_weight)) {
      throw Error("Trainer: the regression weight must be finite and not negative");
    }
    workers_.resize(std::size_t(threads));
  }

  /// One optimisation step on the batch; returns its loss (with dropout, before the step).
  LossTerms step(std::span<const Sample> batch) {
    const LossTerms loss = loss_and_gradient(batch, true);
    adam_.step<T>(net_.parameters(), gradient());
    ++steps_;
    return loss;
  }

  /// The batch's loss and, in gradient(), its gradient with respect to the parameters; with
  /// `training`, dropout is on (the masks of the next step()).
  LossTerms loss_and_gradient(std::span<const Sample> batch, bool training) {
    if (batch.empty()) throw Error("Trainer: empty batch");
    const LossTerms loss = accumulate(batch, training, true);
    std::vector<T>& sum = workers_[0].gradient;
    for (std::size_t w = 1; w < workers_.size(); ++w) {
      for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += workers_[w].gradient[i];
    }
    return loss;
  }
  [[nodiscard]] std::span<const T> gradient() const { return workers_[0].gradient; }

  /// The loss on samples without dropout, without gradients, without changing the network.
  LossTerms evaluate(std::span<const Sample> samples) { return accumulate(samples, false, false); }

  [[nodiscard]] long steps() const noexcept { return steps_; }
  void set_learning_rate(double rate) { adam_.set_learning_rate(rate); }

  /// The optimiser's state and the step count (which seeds dropout), for checkpoints.
  [[nodiscard]] Adam::State state() const { return adam_.state(); }
  /// Goes on from a saved state(); the network's parameters are restored by the caller.
  void restore(Adam::State s) {
    steps_ = s.steps;
    adam_.restore(std::move(s));
  }

 private:
  struct Worker {
    typename Net::Workspace ws;
    std::vector<T> gradient = std::vector<T>(Net::parameter_count);
    double cross_entropy = 0, squared_error = 0;
    std::size_t labelled = 0;
  };

  LossTerms accumulate(std::span<const Sample> batch, bool training, bool with_gradient) {
    std::size_t labelled = 0;
    for (const auto& s : batch) labelled += s.has_regression;
    const double n = double(batch.size());
    const double m = double(std::max<std::size_t>(labelled, 1));
    auto work = [&](std::size_t w) {
      Worker& worker = workers_[w];
      std::fill(worker.gradient.begin(), worker.gradient.end(), T(0));
      worker.cross_entropy = worker.squared_error = 0;
      const std::size_t begin = batch.size() * w / workers_.size();
      const std::size_t end = batch.size() * (w + 1) / workers_.size();
      for (std::size_t i = begin; i < end; ++i) {
        const Sample& s = batch[i];
        Rng masks(derive_seed(seed_, std::uint64_t(steps_)) ^ (std::uint64_t(i) << 32));
        const Eigen::Matrix<T, 3, 1> out = net_.forward(s.patch, s.motion, worker.ws, {training, &masks});
        // Cross-entropy with the label at index 0 (success) or 1, computed stably.
        const double l0 = double(out[0]), l1 = double(out[1]);
        const double top = std::max(l0, l1);
        const double log_sum = top + std::log(std::exp(l0 - top) + std::exp(l1 - top));
        const double p0 = std::exp(l0 - log_sum);
        worker.cross_entropy += log_sum - (s.success ? l0 : l1);
        Eigen::Matrix<T, 3, 1> grad;
        grad[0] = T((p0 - (s.success ? 1.0 : 0.0)) / n);
        grad[1] = T(((1 - p0) - (s.success ? 0.0 : 1.0)) / n);
        grad[2] = T(0);
        if (s.has_regression) {
          const double e = double(out[2]) - double(s.regression);
          worker.squared_error += e * e;
          grad[2] = T(regression_weight_ * 2 * e / m);
        }
        if (with_gradient) net_.backward(s.patch, grad, worker.ws, worker.gradient);
      }
    };
    // Worker w sums the gradient of its own slice, and the slices are added in order: the same
    // result for any scheduling.
    parallel_for(workers_.size(), int(workers_.size()), work);
    LossTerms loss{.regression_weight = regression_weight_};
    for (const Worker& w : workers_) {
      loss.cross_entropy += w.cross_entropy / n;
      loss.squared_error += w.squared_error / m;
    }
    return loss;
  }

  Net& net_;
  Adam adam_;
  std::uint64_t seed_;
  double regression_weight_;
  long steps_ = 0;
  std::vector<Worker> workers_;
};

}  // namespace lmp::nn
