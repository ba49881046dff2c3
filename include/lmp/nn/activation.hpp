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
