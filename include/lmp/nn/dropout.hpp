// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cstddef>
#include <cmath>

#include <lmp/nn/concepts.hpp>

namespace lmp::nn {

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

}  // namespace lmp::nn
