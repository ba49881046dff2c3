// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <vector>

#include <lmp/nn/concepts.hpp>

namespace lmp::nn {

/// y = W x + b with W [Out, In] row-major (PyTorch's nn.Linear layout), then b [Out].
template <int InSize, int OutSize>
struct Linear {
  using In = Shape<InSize>;
  using Out = Shape<OutSize>;
  static constexpr std::size_t weight_count = std::size_t(InSize) * OutSize;
  static constexpr std::size_t parameter_count = weight_count + OutSize;
  static constexpr std::size_t scratch_size = 0;
  static constexpr std::size_t flops = 2 * weight_count;  ///< multiply-adds x 2, per forward pass

  template <class T>
  using Weights = Eigen::Map<const Eigen::Matrix<T, OutSize, InSize, Eigen::RowMajor>>;
  template <class T>
  using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  static std::vector<TensorSpec> tensors() {
    return {{"weight", {std::size_t(OutSize), std::size_t(InSize)}, 0}, {"bias", {std::size_t(OutSize)}, weight_count}};
  }

  template <class T>
  static void forward(const T* params, const T* in, T* out, T*, Mode) {
    Eigen::Map<Eigen::Matrix<T, OutSize, 1>> y(out);
    y.noalias() = Weights<T>(params) * Eigen::Map<const Eigen::Matrix<T, InSize, 1>>(in);
    y += Eigen::Map<const Eigen::Matrix<T, OutSize, 1>>(params + weight_count);
  }

  template <class T>
  static void backward(const T* params, const T* in, const T*, const T* grad_out, T* grad_in, T* grad_params, T*) {
    const Eigen::Map<const Eigen::Matrix<T, OutSize, 1>> g(grad_out);
    Eigen::Map<Eigen::Matrix<T, OutSize, InSize, Eigen::RowMajor>>(grad_params).noalias() +=
        g * Eigen::Map<const Eigen::Matrix<T, InSize, 1>>(in).transpose();
    Eigen::Map<Eigen::Matrix<T, OutSize, 1>>(grad_params + weight_count) += g;
    if (grad_in) {
      Eigen::Map<Eigen::Matrix<T, InSize, 1>>(grad_in).noalias() = Weights<T>(params).transpose() * g;
    }
  }
};

}  // namespace lmp::nn
