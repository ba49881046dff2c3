// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <lmp/nn/concepts.hpp>

namespace lmp::nn {

namespace detail {
template <class... Ls>
constexpr bool shapes_chain() {
  constexpr std::size_t n = sizeof...(Ls);
  if constexpr (n < 2) {
    return true;
  } else {
    using Tuple = std::tuple<Ls...>;
    return []<std::size_t... I>(std::index_sequence<I...>) {
      return (std::is_same_v<typename std::tuple_element_t<I, Tuple>::Out,
                             typename std::tuple_element_t<I + 1, Tuple>::In> && ...);
    }(std::make_index_sequence<n - 1>());
  }
}
}  // namespace detail

/// Layers applied in order. Each layer's output shape must equal the next one's input shape,
/// checked at compile time. Parameters are the layers' parameters one after the other.
template <Layer... Ls>
  requires(sizeof...(Ls) > 0)
class Sequential {
  static_assert(detail::shapes_chain<Ls...>(),
                "nn::Sequential: a layer's output shape differs from the next layer's input shape");
  using Tuple = std::tuple<Ls...>;
  static constexpr std::size_t count = sizeof...(Ls);

  static constexpr auto offsets(std::array<std::size_t, count> sizes) {
    std::array<std::size_t, count + 1> o{};
    for (std::size_t i = 0; i < count; ++i) o[i + 1] = o[i] + sizes[i];
    return o;
  }

 public:
  using In = typename std::tuple_element_t<0, Tuple>::In;
  using Out = typename std::tuple_element_t<count - 1, Tuple>::Out;
  template <std::size_t I>
  using LayerAt = std::tuple_element_t<I, Tuple>;
  static constexpr std::size_t layer_count = count;
  static constexpr std::size_t parameterised_layer_count = ((Ls::parameter_count > 0 ? 1u : 0u) + ...);

  /// Where each layer's parameters, output and scratch start in the flat arrays.
  static constexpr auto parameter_offsets = offsets({Ls::parameter_count...});
  static constexpr auto activation_offsets = offsets({Ls::Out::size...});
  static constexpr auto scratch_offsets = offsets({Ls::scratch_size...});
  static constexpr std::size_t parameter_count = parameter_offsets[count];
  static constexpr std::size_t activation_size = activation_offsets[count];
  static constexpr std::size_t scratch_size = scratch_offsets[count];
  static constexpr std::size_t flops = (Ls::flops + ...);  ///< multiply-adds x 2, per forward pass

  /// The activations and scratch of one pass, kept for backward. Allocate once, reuse.
  template <class T>
  struct Workspace {
    std::vector<T> activations = std::vector<T>(activation_size);
    std::vector<T> scratch = std::vector<T>(scratch_size);
    std::vector<T> gradient;  // backward's ping-pong buffers, allocated by the first backward
    [[nodiscard]] const T* output() const { return activations.data() + activation_offsets[count - 1]; }
  };

  /// Runs every layer; the result is ws.output() (Out::size values).
  template <class T>
  static void forward(const T* params, const T* in, Workspace<T>& ws, Mode mode = {}) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (LayerAt<I>::template forward<T>(params + parameter_offsets[I], input_of<I>(in, ws), output_of<I>(ws),
                                       ws.scratch.data() + scratch_offsets[I], mode),
       ...);
    }(std::make_index_sequence<count>());
  }

  /// Backpropagates grad_out (Out::size values) through the pass recorded in ws: adds the
  /// parameters' gradient to grad_params and writes the input's to grad_in unless it is null.
  template <class T>
  static void backward(const T* params, const T* in, Workspace<T>& ws, const T* grad_out, T* grad_in,
                       T* grad_params) {
    if (ws.gradient.empty()) ws.gradient.resize(2 * max_activation());
    const T* g = grad_out;
    T* const buffers[2] = {ws.gradient.data(), ws.gradient.data() + max_activation()};
    [&]<std::size_t... R>(std::index_sequence<R...>) {
      (([&] {
         constexpr std::size_t L = count - 1 - R;  // layers in reverse order
         T* const target = L == 0 ? grad_in : buffers[R % 2];
         LayerAt<L>::template backward<T>(params + parameter_offsets[L], input_of<L>(in, ws), output_of<L>(ws), g,
                                          target, grad_params + parameter_offsets[L],
                                          ws.scratch.data() + scratch_offsets[L]);
         g = target;
       }()),
       ...);
    }(std::make_index_sequence<count>());
  }

  /// The parameter tensors of the layers that have any, in order: (layer index, spec).
  static std::vector<std::pair<std::size_t, TensorSpec>> tensors() {
    std::vector<std::pair<std::size_t, TensorSpec>> all;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (([&] {
         for (TensorSpec t : LayerAt<I>::tensors()) {
           t.offset += parameter_offsets[I];
           all.emplace_back(I, std::move(t));
         }
       }()),
       ...);
    }(std::make_index_sequence<count>());
    return all;
  }

 private:
  template <std::size_t I, class T>
  static const T* input_of(const T* in, const Workspace<T>& ws) {
    if constexpr (I == 0) {
      return in;
    } else {
      return ws.activations.data() + activation_offsets[I - 1];
    }
  }
  template <std::size_t I, class T>
  static T* output_of(Workspace<T>& ws) {
    return ws.activations.data() + activation_offsets[I];
  }
  static constexpr std::size_t max_activation() {
    std::size_t m = In::size;
    ((m = Ls::Out::size > m ? Ls::Out::size : m), ...);
    return m;
  }
};

}  // namespace lmp::nn
