// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <lmp/error.hpp>

namespace lmp::nn {

/// Adam's hyper-parameters (Kingma & Ba 2015; the defaults of PyTorch and Keras).
struct AdamParams {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

/// The Adam optimiser over a flat parameter vector, with bias correction (Algorithm 1 of the paper).
class Adam {
 public:
  explicit Adam(std::size_t size, AdamParams params = {}) : params_(params), m_(size, 0.0), v_(size, 0.0) {}

  /// One step: params -= lr m_hat / (sqrt(v_hat) + eps).
  template <class T>
  void step(std::span<T> parameters, std::span<const T> gradient) {
    if (parameters.size() != m_.size() || gradient.size() != m_.size()) {
      throw Error("Adam::step: parameter and gradient sizes differ from the optimiser's");
    }
    ++t_;
    const double c1 = 1 - std::pow(params_.beta1, double(t_));
    const double c2 = 1 - std::pow(params_.beta2, double(t_));
    for (std::size_t i = 0; i < m_.size(); ++i) {
      const double g = double(gradient[i]);
      m_[i] = params_.beta1 * m_[i] + (1 - params_.beta1) * g;
      v_[i] = params_.beta2 * v_[i] + (1 - params_.beta2) * g * g;
      parameters[i] -= T(params_.learning_rate * (m_[i] / c1) / (std::sqrt(v_[i] / c2) + params_.epsilon));
    }
  }

  [[nodiscard]] long steps() const noexcept { return t_; }
  /// For schedules: later steps take this rate; the moments are kept.
  /// \throws lmp::Error unless the rate is positive and finite.
  void set_learning_rate(double rate) {
    if (!(rate > 0) || !std::isfinite(rate)) throw Error("Adam: the learning rate must be positive and finite");
    params_.learning_rate = rate;
  }

  /// What a step depends on besides the gradient: the moment estimates and the step count
  /// (saved in training checkpoints, so that a resumed run takes the same steps).
  struct State {
    std::vector<double> m, v;
    long steps = 0;
  };
  [[nodiscard]] State state() const { return {m_, v_, t_}; }
  /// \throws lmp::Error if the state is for another parameter count or has a negative count.
  void restore(State s) {
    if (s.m.size() != m_.size() || s.v.size() != v_.size() || s.steps < 0) {
      throw Error("Adam: a saved state for " + std::to_string(s.m.size()) + " parameters and step " + std::to_string(s.steps) +
                  " does not fit this optimiser of " + std::to_string(m_.size()));
    }
    m_ = std::move(s.m), v_ = std::move(s.v), t_ = s.steps;
  }

 private:
  AdamParams params_;
  std::vector<double> m_;
  std::vector<double> v_;
  long t_ = 0;
};

}  // namespace lmp::nn
