// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include <lmp/nn/concepts.hpp>

namespace lmp::nn {

/// 2-D convolution with a square K x K kernel, stride S and no padding ("valid"), as PyTorch's
/// nn.Conv2d: weight [OutC, InC, K, K], bias [OutC].
///
/// It runs as one matrix product: the input is unfolded into a (InC K K) x (Ho Wo) matrix
/// (im2col, in the scratch space), multiplied by the weight matrix [OutC, InC K K].
template <class InShape, int OutChannels, int K, int S = 1>
struct Conv2d {
  static_assert(K >= 1 && S >= 1, "nn::Conv2d: kernel and stride must be positive");
  static_assert(InShape::height >= K && InShape::width >= K,
                "nn::Conv2d: the kernel is larger than the input");
  static constexpr int in_channels = InShape::channels;
  static constexpr int out_height = (InShape::height - K) / S + 1;
  static constexpr int out_width = (InShape::width - K) / S + 1;
  static constexpr int pixels = out_height * out_width;
  static constexpr int patch = in_channels * K * K;  // unfolded rows
  using In = InShape;
  using Out = Shape<OutChannels, out_height, out_width>;
  static constexpr std::size_t weight_count = std::size_t(OutChannels) * patch;
  static constexpr std::size_t parameter_count = weight_count + OutChannels;
  static constexpr std::size_t scratch_size = std::size_t(patch) * pixels;

  static std::vector<TensorSpec> tensors() {
    return {{"weight", {std::size_t(OutChannels), std::size_t(in_channels), std::size_t(K), std::size_t(K)}, 0},
            {"bias", {std::size_t(OutChannels)}, weight_count}};
  }

  template <class T>
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// cols(r = (c K + ky) K + kx, p = y Wo + x) = in(c, y S + ky, x S + kx).
  template <class T>
  static void unfold(const T* in, T* cols) {
    for (int c = 0; c < in_channels; ++c) {
      for (int ky = 0; ky < K; ++ky) {
        for (int kx = 0; kx < K; ++kx) {
          T* row = cols + std::size_t((c * K + ky) * K + kx) * pixels;
          for (int y = 0; y < out_height; ++y) {
            const T* src = in + (std::size_t(c) * In::height + std::size_t(y * S + ky)) * In::width + kx;
            T* dst = row + std::size_t(y) * out_width;
            if constexpr (S == 1) {
              std::copy(src, src + out_width, dst);
            } else {
              for (int x = 0; x < out_width; ++x) dst[x] = src[x * S];
            }
          }
        }
      }
    }
  }

  template <class T>
  static void forward(const T* params, const T* in, T* out, T* cols, Mode) {
    unfold(in, cols);
    const Eigen::Map<const Matrix<T>> w(params, OutChannels, patch);
    const Eigen::Map<const Matrix<T>> x(cols, patch, pixels);
    Eigen::Map<Matrix<T>> y(out, OutChannels, pixels);
    y.noalias() = w * x;
    y.colwise() += Eigen::Map<const Eigen::Matrix<T, OutChannels, 1>>(params + weight_count);
  }

  template <class T>
  static void backward(const T* params, const T*, const T*, const T* grad_out, T* grad_in, T* grad_params,
                       T* cols) {
    const Eigen::Map<const Matrix<T>> g(grad_out, OutChannels, pixels);
    const Eigen::Map<const Matrix<T>> unfolded(cols, patch, pixels);  // still holds forward's unfolding
    Eigen::Map<Matrix<T>>(grad_params, OutChannels, patch).noalias() += g * unfolded.transpose();
    Eigen::Map<Eigen::Matrix<T, OutChannels, 1>>(grad_params + weight_count) += g.rowwise().sum();
    if (!grad_in) return;
    // The gradient of the unfolded input, folded back (col2im) by summing overlaps.
    Matrix<T> grad_cols = Eigen::Map<const Matrix<T>>(params, OutChannels, patch).transpose() * g;
    std::fill(grad_in, grad_in + In::size, T(0));
    for (int c = 0; c < in_channels; ++c) {
      for (int ky = 0; ky < K; ++ky) {
        for (int kx = 0; kx < K; ++kx) {
          const T* row = grad_cols.data() + std::size_t((c * K + ky) * K + kx) * pixels;
          for (int y = 0; y < out_height; ++y) {
            T* dst = grad_in + (std::size_t(c) * In::height + std::size_t(y * S + ky)) * In::width + kx;
            for (int x = 0; x < out_width; ++x) dst[x * S] += row[y * out_width + x];
          }
        }
      }
    }
  }
};

/// Max pooling with a K x K window and stride S, no padding, rounding down (PyTorch's default).
template <class InShape, int K, int S = K>
struct MaxPool2d {
  static_assert(K >= 1 && S >= 1, "nn::MaxPool2d: window and stride must be positive");
  static_assert(InShape::height >= K && InShape::width >= K, "nn::MaxPool2d: the window is larger than the input");
  static constexpr int out_height = (InShape::height - K) / S + 1;
  static constexpr int out_width = (InShape::width - K) / S + 1;
  using In = InShape;
  using Out = Shape<InShape::channels, out_height, out_width>;
  static constexpr std::size_t parameter_count = 0;
  static constexpr std::size_t scratch_size = 0;
  static std::vector<TensorSpec> tensors() { return {}; }

  template <class T>
  static void forward(const T*, const T* in, T* out, T*, Mode) {
    for (int c = 0; c < In::channels; ++c) {
      const T* plane = in + std::size_t(c) * In::height * In::width;
      for (int y = 0; y < out_height; ++y) {
        T* dst = out + (std::size_t(c) * out_height + y) * out_width;
        const T* top = plane + std::size_t(y * S) * In::width;
        for (int x = 0; x < out_width; ++x) dst[x] = top[x * S];
        for (int ky = 0; ky < K; ++ky) {
          const T* src = top + std::size_t(ky) * In::width;
          for (int kx = 0; kx < K; ++kx) {
            for (int x = 0; x < out_width; ++x) dst[x] = std::max(dst[x], src[x * S + kx]);
          }
        }
      }
    }
  }

  /// Routes each output's gradient to the first input of its window holding the maximum (the
  /// window's scan order, as PyTorch's CPU kernel).
  template <class T>
  static void backward(const T*, const T* in, const T* out, const T* grad_out, T* grad_in, T*, T*) {
    if (!grad_in) return;
    std::fill(grad_in, grad_in + In::size, T(0));
    for (int c = 0; c < In::channels; ++c) {
      const T* plane = in + std::size_t(c) * In::height * In::width;
      T* grad_plane = grad_in + std::size_t(c) * In::height * In::width;
      for (int y = 0; y < out_height; ++y) {
        for (int x = 0; x < out_width; ++x) {
          const std::size_t o = (std::size_t(c) * out_height + y) * out_width + x;
          bool routed = false;
          for (int ky = 0; ky < K && !routed; ++ky) {
            for (int kx = 0; kx < K && !routed; ++kx) {
              const std::size_t i = std::size_t(y * S + ky) * In::width + std::size_t(x * S + kx);
              if (plane[i] == out[o]) {
                grad_plane[i] += grad_out[o];
                routed = true;
              }
            }
          }
        }
      }
    }
  }
};

}  // namespace lmp::nn
