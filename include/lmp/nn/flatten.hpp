// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cstddef>

#include <lmp/nn/concepts.hpp>

namespace lmp::nn {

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

}  // namespace lmp::nn
