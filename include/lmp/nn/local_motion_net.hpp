// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/nn/activation.hpp>
#include <lmp/nn/concepts.hpp>
#include <lmp/nn/dropout.hpp>
#include <lmp/nn/linear.hpp>
#include <lmp/nn/sequential.hpp>

namespace lmp::nn {

/// What the network estimates for one motion.
template <class T>
struct Estimate {
  T success;        ///< probability that the motion succeeds: softmax(logits)[0]
  T regression;     ///< duration or distance
  T success_logit;  ///< logits[0]
  T failure_logit;  ///< logits[1]
};

/// A two-input local-motion network (Guzzi et al. 2020, Fig. 5): a trunk maps the patch
/// (1 x S x S) to a feature vector f; a head maps concat(f, m) for a motion vector m to
/// success logits (two-way softmax, index 0 = success) and a regression value:
///   fc1 (F + M -> H1), ReLU, dropout, fc2 (H1 -> H2), ReLU, then success (H2 -> 2) and
///   regression (H2 -> 1).
/// `Arch` supplies the trunk (an nn::Sequential), its parameterised layers' names, and the
/// head's sizes; see architectures.hpp.
///
/// Planners call features() once per tree node and the head once per candidate motion;
/// evaluate() is exactly head(features(patch), m).
/// \note The network is read-only once loaded: threads can share it, each with its own Workspace.
template <class ArchT, class T = float>
class LocalMotionNet {
 public:
  using Scalar = T;
  using Arch = ArchT;
  using Trunk = typename Arch::Trunk;
  static constexpr int patch_size = Arch::patch_size;
  static constexpr int feature_size = int(Trunk::Out::size);
  static constexpr int motion_size = Arch::motion_size;
  static constexpr int hidden1 = Arch::hidden1;
  static constexpr int hidden2 = Arch::hidden2;
  static_assert(std::is_same_v<typename Trunk::In, Shape<1, patch_size, patch_size>>,
                "LocalMotionNet: the trunk must take a 1 x patch_size x patch_size patch");
  static_assert(Arch::trunk_names.size() == Trunk::parameterised_layer_count,
                "LocalMotionNet: Arch::trunk_names needs one name per trunk layer with parameters");
  using Head = Sequential<Linear<feature_size + motion_size, hidden1>, Relu<Shape<hidden1>>,
                          Dropout<Shape<hidden1>, Arch::head_dropout_percent>, Linear<hidden1, hidden2>,
                          Relu<Shape<hidden2>>, Linear<hidden2, 3>>;  // outputs: 2 logits, regression

  static constexpr std::size_t trunk_parameters = Trunk::parameter_count;
  static constexpr std::size_t parameter_count = trunk_parameters + Head::parameter_count;
  static constexpr std::size_t patch_values = std::size_t(patch_size) * patch_size;
  static constexpr std::size_t feature_flops = Trunk::flops;  ///< multiply-adds x 2 of features()
  static constexpr std::size_t head_flops = Head::flops;      ///< of head() for one motion

  using Features = Eigen::Matrix<T, feature_size, 1>;
  using Motion = Eigen::Matrix<T, motion_size, 1>;

  /// Activations of one evaluation; one per thread.
  struct Workspace {
    typename Trunk::template Workspace<T> trunk;
    typename Head::template Workspace<T> head;
    std::vector<T> head_input = std::vector<T>(feature_size + motion_size);
    std::vector<T> head_input_gradient = std::vector<T>(feature_size + motion_size);
  };

  /// A network with all parameters zero; load weights with lmp::nn::load_weights or set them.
  LocalMotionNet() : parameters_(parameter_count, T(0)) {}

  [[nodiscard]] std::span<T> parameters() { return parameters_; }
  [[nodiscard]] std::span<const T> parameters() const { return parameters_; }

  /// What the motion inputs mean to these weights: the head sees scale[k] * m[k] for a motion m
  /// in the setup's units (the diffdrive's v in m/s and omega in rad/s, the rover's target in
  /// metres). Ones, the published convention, unless the weight file says otherwise (its
  /// "motion_scale" metadata: lmp trains the diffdrive on v / 0.08, of the order of omega).
  [[nodiscard]] const Motion& motion_scale() const { return motion_scale_; }
  /// \throws lmp::Error unless every factor is finite and not zero.
  void set_motion_scale(const Motion& scale) {
    if (!scale.allFinite() || (scale.array() == T(0)).any()) {
      throw Error(std::string(Arch::name) + ": motion scale factors must be finite and not zero");
    }
    motion_scale_ = scale;
  }

  /// The trunk's output for a patch of patch_size^2 values, row-major (lmp::Patch layout).
  Features features(const T* patch, Workspace& ws) const {
    Trunk::forward(parameters_.data(), patch, ws.trunk);
    return Eigen::Map<const Features>(ws.trunk.output());
  }

  /// The head for one motion.
  Estimate<T> head(const Features& f, const Motion& m) const {
    const HeadWeights h(parameters_.data() + trunk_parameters);
    Eigen::Matrix<T, hidden1, 1> z1 = h.b1;
    z1.noalias() += h.w1.template leftCols<feature_size>() * f;
    z1.noalias() += h.w1.template rightCols<motion_size>() * m.cwiseProduct(motion_scale_);
    Eigen::Matrix<T, hidden2, 1> z2 = h.b2;
    z2.noalias() += h.w2 * z1.cwiseMax(T(0));
    Eigen::Matrix<T, 3, 1> out = h.b3;
    out.noalias() += h.w3 * z2.cwiseMax(T(0));
    return {softmax2_first(out[0], out[1]), out[2], out[0], out[1]};
  }

  /// The head for many motions from one feature vector: the features' share of fc1 is computed
  /// once, then the motions go through in blocks of `block` as matrix products.
  void head(const Features& f, std::span<const Motion> motions, std::span<Estimate<T>> out) const {
    if (out.size() < motions.size()) throw Error("LocalMotionNet::head: output span too short");
    const HeadWeights h(parameters_.data() + trunk_parameters);
    Eigen::Matrix<T, hidden1, 1> base = h.b1;
    base.noalias() += h.w1.template leftCols<feature_size>() * f;
    const Eigen::Matrix<T, hidden1, motion_size> w1m = h.w1.template rightCols<motion_size>();
    const auto& w2 = h.w2;
    const auto& b2 = h.b2;
    const auto& w3 = h.w3;
    const auto& b3 = h.b3;

    Eigen::Matrix<T, motion_size, block> m;
    Eigen::Matrix<T, hidden1, block> z1;
    Eigen::Matrix<T, hidden2, block> z2;
    Eigen::Matrix<T, 3, block> o;
    for (std::size_t start = 0; start < motions.size(); start += block) {
      const std::size_t n = std::min<std::size_t>(block, motions.size() - start);
      for (std::size_t k = 0; k < n; ++k) m.col(Eigen::Index(k)) = motions[start + k].cwiseProduct(motion_scale_);
      for (std::size_t k = n; k < std::size_t(block); ++k) m.col(Eigen::Index(k)).setZero();
      z1.noalias() = w1m * m;
      z1 = (z1.colwise() + base).cwiseMax(T(0));
      z2.noalias() = w2 * z1;
      z2 = (z2.colwise() + b2).cwiseMax(T(0));
      o.noalias() = w3 * z2;
      o.colwise() += b3;
      for (std::size_t k = 0; k < n; ++k) {
        const auto c = o.col(Eigen::Index(k));
        out[start + k] = {softmax2_first(c[0], c[1]), c[2], c[0], c[1]};
      }
    }
  }

  /// head(features(patch), m).
  Estimate<T> evaluate(const T* patch, const Motion& m, Workspace& ws) const { return head(features(patch, ws), m); }

  /// The generic (training) forward pass through trunk and head in `mode`; returns the three
  /// raw outputs (logit 0, logit 1, regression) and keeps the activations in ws for backward.
  Eigen::Matrix<T, 3, 1> forward(const T* patch, const Motion& m, Workspace& ws, Mode mode) const {
    Trunk::forward(parameters_.data(), patch, ws.trunk, mode);
    std::copy(ws.trunk.output(), ws.trunk.output() + feature_size, ws.head_input.begin());
    const Motion scaled = m.cwiseProduct(motion_scale_);
    std::copy(scaled.data(), scaled.data() + motion_size, ws.head_input.begin() + feature_size);
    Head::forward(parameters_.data() + trunk_parameters, ws.head_input.data(), ws.head, mode);
    return Eigen::Map<const Eigen::Matrix<T, 3, 1>>(ws.head.output());
  }

  /// Adds to `gradient` (parameter_count values) the gradient of a loss whose derivative with
  /// respect to the three raw outputs of the last forward() is grad_out.
  void backward(const T* patch, const Eigen::Matrix<T, 3, 1>& grad_out, Workspace& ws, std::span<T> gradient) const {
    Head::backward(parameters_.data() + trunk_parameters, ws.head_input.data(), ws.head, grad_out.data(),
                   ws.head_input_gradient.data(), gradient.data() + trunk_parameters);
    Trunk::backward(parameters_.data(), patch, ws.trunk, ws.head_input_gradient.data(), static_cast<T*>(nullptr),
                    gradient.data());
  }

  /// Every parameter tensor: its safetensors name, PyTorch shape and offset into parameters().
  static std::vector<TensorSpec> tensors_with_names(std::vector<std::string>& names) {
    std::vector<TensorSpec> specs;
    names.clear();
    const auto trunk = Trunk::tensors();
    std::size_t rank = 0;  // of the tensor's layer among the layers with parameters
    for (std::size_t i = 0; i < trunk.size(); ++i) {
      if (i > 0 && trunk[i].first != trunk[i - 1].first) ++rank;
      names.push_back("trunk." + std::string(Arch::trunk_names[rank]) + "." + std::string(trunk[i].second.suffix));
      specs.push_back(trunk[i].second);
    }
    const char* head_names[] = {"fc1", "fc2"};
    std::size_t k = 0;
    for (auto [layer, spec] : Head::tensors()) {
      spec.offset += trunk_parameters;
      if (layer + 1 < Head::layer_count) {
        names.push_back("head." + std::string(head_names[k / 2]) + "." + std::string(spec.suffix));
        specs.push_back(spec);
        ++k;
        continue;
      }
      // The last layer holds both output heads: rows 0-1 success, row 2 regression.
      const bool weight = spec.suffix == "weight";
      specs.push_back({spec.suffix, weight ? std::vector<std::size_t>{2, std::size_t(hidden2)} : std::vector<std::size_t>{2}, spec.offset});
      names.push_back("head.success." + std::string(spec.suffix));
      specs.push_back({spec.suffix, weight ? std::vector<std::size_t>{1, std::size_t(hidden2)} : std::vector<std::size_t>{1},
                       spec.offset + (weight ? 2 * std::size_t(hidden2) : 2)});
      names.push_back("head.regression." + std::string(spec.suffix));
    }
    return specs;
  }

 private:
  static constexpr int block = 16;

  /// The head's weights in place: fc1, fc2 and the output layer (rows: 2 logits, regression).
  struct HeadWeights {
    template <int R, int C>
    using Matrix = Eigen::Map<const Eigen::Matrix<T, R, C, Eigen::RowMajor>>;
    template <int R>
    using Vector = Eigen::Map<const Eigen::Matrix<T, R, 1>>;
    static constexpr std::size_t fc1 = std::size_t(hidden1) * (feature_size + motion_size);
    static constexpr std::size_t fc2 = std::size_t(hidden2) * hidden1;
    explicit HeadWeights(const T* p)
        : w1(p), b1(p + fc1), w2(p + fc1 + hidden1), b2(p + fc1 + hidden1 + fc2),
          w3(p + fc1 + hidden1 + fc2 + hidden2), b3(p + fc1 + hidden1 + fc2 + hidden2 + 3 * hidden2) {}
    Matrix<hidden1, feature_size + motion_size> w1;
    Vector<hidden1> b1;
    Matrix<hidden2, hidden1> w2;
    Vector<hidden2> b2;
    Matrix<3, hidden2> w3;
    Vector<3> b3;
  };

  std::vector<T> parameters_;
  Motion motion_scale_ = Motion::Ones();
};

}  // namespace lmp::nn
