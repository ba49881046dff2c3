// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>

#include <lmp/nn/concepts.hpp>

namespace lmp::nn {

namespace detail {
template <class In, int K, int S>
using PooledShape = Shape<In::channels, (In::height - K) / S + 1, (In::width - K) / S + 1>;
}  // namespace detail

/// Max pooling with a K x K window and stride S, no padding, rounding down (PyTorch's default).
template <class InShape, int K, int S = K>
struct MaxPool2d : ParameterFreeLayer<InShape, detail::PooledShape<InShape, K, S>> {
  static_assert(K >= 1 && S >= 1, "nn::MaxPool2d: window and stride must be positive");
  static_assert(InShape::height >= K && InShape::width >= K, "nn::MaxPool2d: the window is larger than the input");
  using In = InShape;
  using Out = detail::PooledShape<InShape, K, S>;
  static constexpr int out_height = Out::height;
  static constexpr int out_width = Out::width;

  template <class T>
  static void forward(const T*, const T* in, T* out, T*, Mode) {
    if constexpr (K == 2 && S == 2) {  // the common case, in one vectorisable pass
      for (int c = 0; c < In::channels; ++c) {
        for (int y = 0; y < out_height; ++y) {
          const T* a = in + (std::size_t(c) * In::height + std::size_t(2 * y)) * In::width;
          const T* b = a + In::width;
          T* dst = out + (std::size_t(c) * out_height + y) * out_width;
          for (int x = 0; x < out_width; ++x) {
            dst[x] = std::max(std::max(a[2 * x], a[2 * x + 1]), std::max(b[2 * x], b[2 * x + 1]));
          }
        }
      }
      return;
    }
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
