// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <concepts>
#include <cstddef>
#include <string_view>
#include <type_traits>
#include <vector>

#include <lmp/random.hpp>

namespace lmp::nn {

/// The shape of an activation: channels x height x width, stored channel-major (as PyTorch's
/// NCHW without the batch). A vector of n values is Shape<n, 1, 1>.
template <int C, int H = 1, int W = 1>
struct Shape {
  static_assert(C > 0 && H > 0 && W > 0, "nn::Shape: every dimension must be positive");
  static constexpr int channels = C;
  static constexpr int height = H;
  static constexpr int width = W;
  static constexpr std::size_t size = std::size_t(C) * H * W;
};

template <class T>
inline constexpr bool is_shape_v = false;
template <int C, int H, int W>
inline constexpr bool is_shape_v<Shape<C, H, W>> = true;

/// How a forward pass runs: in training, dropout draws its masks from `rng`.
struct Mode {
  bool training = false;
  Rng* rng = nullptr;
};

/// A named parameter tensor of a layer, in PyTorch's layout (e.g. conv weight [out, in, kh, kw]).
struct TensorSpec {
  std::string_view suffix;          ///< "weight" or "bias"
  std::vector<std::size_t> shape;
  std::size_t offset;               ///< into the layer's parameters
};

/// The members of a layer without parameters: it inherits them and defines forward/backward.
template <class InShape, class OutShape, std::size_t Scratch = 0>
struct ParameterFreeLayer {
  using In = InShape;
  using Out = OutShape;
  static constexpr std::size_t parameter_count = 0;
  static constexpr std::size_t scratch_size = Scratch;
  static constexpr std::size_t flops = 0;
  static std::vector<TensorSpec> tensors() { return {}; }
};

/// A layer whose shapes live in its type. Parameters and scratch space are flat arrays owned
/// by the caller (a network owns one parameter vector for all its layers, which makes Adam,
/// gradient sums and weight files simple); a layer object holds no state.
///
/// - `forward(params, in, out, scratch, mode)` writes Out::size values from In::size values.
/// - `backward(params, in, out, grad_out, grad_in, grad_params, scratch)` adds the gradient of
///   the parameters to `grad_params` and writes the gradient of the input to `grad_in` (skipped
///   when it is null), given the forward pass's in, out and scratch.
template <class L>
concept Layer = requires(const double* cp, double* p, Mode mode) {
  requires is_shape_v<typename L::In>;
  requires is_shape_v<typename L::Out>;
  { L::parameter_count } -> std::convertible_to<std::size_t>;
  { L::scratch_size } -> std::convertible_to<std::size_t>;
  { L::flops } -> std::convertible_to<std::size_t>;  // multiply-adds x 2 per forward pass
  { L::template forward<double>(cp, cp, p, p, mode) };
  { L::template backward<double>(cp, cp, cp, cp, p, p, p) };
  { L::tensors() } -> std::same_as<std::vector<TensorSpec>>;
};

}  // namespace lmp::nn
