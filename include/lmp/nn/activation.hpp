// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <lmp/nn/concepts.hpp>

namespace lmp::nn {

/// max(x, 0), element-wise.
template <class S>
struct Relu : ParameterFreeLayer<S, S> {
  template <class T>
  static void forward(const T*, const T* in, T* out, T*, Mode) {
    for (std::size_t i = 0; i < S::size; ++i) out[i] = std::max(in[i], T(0));
  }
  template <class T>
  static void backward(const T*, const T* in, const T*, const T* grad_out, T* grad_in, T*, T*) {
    if (!grad_in) return;
    for (std::size_t i = 0; i < S::size; ++i) grad_in[i] = in[i] > 0 ? grad_out[i] : T(0);
  }
};

/// Channel-major flattening, as torch.flatten(x, 1): the values stay where they are.
template <class S>
struct Flatten : ParameterFreeLayer<S, Shape<int(S::size)>> {
  template <class T>
  static void forward(const T*, const T* in, T* out, T*, Mode) {
    std::copy(in, in + S::size, out);
  }
  template <class T>
  static void backward(const T*, const T*, const T*, const T* grad_out, T* grad_in, T*, T*) {
    if (grad_in) std::copy(grad_out, grad_out + S::size, grad_in);
  }
};

/// Inverted dropout: in training, zeroes each value with probability P/100 and scales the rest
/// by 1 / (1 - P/100); otherwise the identity. (P is in percent so that it can be a template
/// argument.) The mask lives in the scratch space between forward and backward.
template <class S, int P>
struct Dropout : ParameterFreeLayer<S, S, S::size> {
  static_assert(P >= 0 && P < 100, "nn::Dropout: the drop probability must be in [0, 100) percent");
  static constexpr double probability = P / 100.0;

  template <class T>
  static void forward(const T*, const T* in, T* out, T* mask, Mode mode) {
    if (!mode.training || P == 0 || !mode.rng) {
      std::copy(in, in + S::size, out);
      std::fill(mask, mask + S::size, T(1));
      return;
    }
    const T keep_scale = T(1) / T(1 - probability);
    for (std::size_t i = 0; i < S::size; ++i) {
      mask[i] = uniform01(*mode.rng) < probability ? T(0) : keep_scale;
      out[i] = in[i] * mask[i];
    }
  }
  template <class T>
  static void backward(const T*, const T*, const T*, const T* grad_out, T* grad_in, T*, T* mask) {
    if (!grad_in) return;
    for (std::size_t i = 0; i < S::size; ++i) grad_in[i] = grad_out[i] * mask[i];
  }
};

/// Softmax over a vector: exp(x_i - max x) / sum_j exp(x_j - max x), stable for any logits.
template <class S>
struct Softmax : ParameterFreeLayer<S, S> {
  template <class T>
  static void forward(const T*, const T* in, T* out, T*, Mode) {
    const T top = *std::max_element(in, in + S::size);
    T sum = 0;
    for (std::size_t i = 0; i < S::size; ++i) sum += out[i] = std::exp(in[i] - top);
    for (std::size_t i = 0; i < S::size; ++i) out[i] /= sum;
  }
  /// d out_i / d in_j = out_i (delta_ij - out_j), so grad_in = out * (grad_out - <grad_out, out>).
  template <class T>
  static void backward(const T*, const T*, const T* out, const T* grad_out, T* grad_in, T*, T*) {
    if (!grad_in) return;
    T dot = 0;
    for (std::size_t i = 0; i < S::size; ++i) dot += grad_out[i] * out[i];
    for (std::size_t i = 0; i < S::size; ++i) grad_in[i] = out[i] * (grad_out[i] - dot);
  }
};

/// The probability of class 0 of a two-way softmax over logits (l0, l1), computed stably.
template <class T>
T softmax2_first(T l0, T l1) {
  return T(1) / (T(1) + std::exp(l1 - l0));
}

}  // namespace lmp::nn
