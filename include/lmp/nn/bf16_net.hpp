// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include <lmp/nn/bf16.hpp>
#include <lmp/nn/conv2d_bf16.hpp>
#include <lmp/nn/local_motion_net.hpp>
#include <lmp/nn/max_pool2d.hpp>

namespace lmp::nn {

namespace detail {
template <class L>
struct is_direct_conv : std::false_type {};
template <class In, int OutC, int K>
struct is_direct_conv<Conv2d<In, OutC, K, 1>> : std::true_type {};
template <class L>
struct is_pool_2x2 : std::false_type {};
template <class In>
struct is_pool_2x2<MaxPool2d<In, 2, 2>> : std::true_type {};
template <class L>
struct is_relu : std::false_type {};
template <class S>
struct is_relu<Relu<S>> : std::true_type {};
}  // namespace detail

/// A LocalMotionNet whose trunk convolutions run in bfloat16 (Bf16Conv2d: inputs and weights
/// rounded to bfloat16, products summed in float); pooling, activations, the trunk's dense layer
/// and the head stay in float. The drop-in for the float network wherever one is used
/// (CnnModel, planners): the same features(), head() and evaluate(). On a CPU without AVX-512
/// BF16 it runs the float network (accelerated() says which).
template <class Net>
class Bf16Net {
  using Trunk = typename Net::Trunk;
  template <std::size_t I>
  using LayerAt = typename Trunk::template LayerAt<I>;
  static constexpr std::size_t count = Trunk::layer_count;

  template <std::size_t I>
  static constexpr bool converted = detail::is_direct_conv<LayerAt<I>>::value;
  // Layer I, a converted convolution, runs with the 2 x 2 pool and the ReLU after it.
  template <std::size_t I>
  static constexpr bool fused = [] {
    if constexpr (converted<I> && I + 2 < count) {
      return detail::is_pool_2x2<LayerAt<I + 1>>::value && detail::is_relu<LayerAt<I + 2>>::value &&
             Bf16Conv2d<LayerAt<I>>::can_pool;
    }
    return false;
  }();
  // Layer I ran within a fused convolution before it.
  template <std::size_t I>
  static constexpr bool skipped = [] {
    if constexpr (I >= 2) return fused<I - 1> || fused<I - 2>;
    if constexpr (I == 1) return fused<0>;
    return false;
  }();
  // Packed weights of the converted layers, and the largest pair buffer among them.
  static constexpr auto packed_offsets = []<std::size_t... I>(std::index_sequence<I...>) {
    constexpr std::array<std::size_t, count> sizes{[] {
      if constexpr (converted<I>) return Bf16Conv2d<LayerAt<I>>::packed_size;
      return std::size_t(0);
    }()...};
    std::array<std::size_t, count + 1> o{};
    for (std::size_t i = 0; i < count; ++i) o[i + 1] = o[i] + sizes[i];
    return o;
  }(std::make_index_sequence<count>());
  static constexpr std::size_t pairs_size = []<std::size_t... I>(std::index_sequence<I...>) {
    std::size_t m = 0;
    ((m = std::max(m, [] {
        if constexpr (converted<I>) return Bf16Conv2d<LayerAt<I>>::pairs_size;
        return std::size_t(0);
      }())),
     ...);
    return m;
  }(std::make_index_sequence<count>());

 public:
  static_assert(std::is_same_v<typename Net::Scalar, float>, "Bf16Net: the network must be a float network");
  using Scalar = float;
  using Arch = typename Net::Arch;
  using Features = typename Net::Features;
  using Motion = typename Net::Motion;
  static constexpr int patch_size = Net::patch_size;
  static constexpr int feature_size = Net::feature_size;
  static constexpr int motion_size = Net::motion_size;
  static constexpr std::size_t patch_values = Net::patch_values;
  static constexpr std::size_t feature_flops = Net::feature_flops;
  static constexpr std::size_t head_flops = Net::head_flops;

  /// The float network's workspace and the bfloat16 input pairs; one per thread.
  struct Workspace {
    typename Net::Workspace net;
    std::vector<std::uint32_t> pairs = std::vector<std::uint32_t>(pairs_size);
  };

  /// Rounds the network's convolution weights to bfloat16, once.
  explicit Bf16Net(Net net) : net_(std::move(net)), packed_(packed_offsets[count]) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (([&] {
         if constexpr (converted<I>) {
           Bf16Conv2d<LayerAt<I>>::pack(net_.parameters().data() + Trunk::parameter_offsets[I],
                                        packed_.data() + packed_offsets[I]);
         }
       }()),
       ...);
    }(std::make_index_sequence<count>());
  }

  /// Whether features() runs in bfloat16 here: the CPU has AVX-512 BF16 (else it runs in float).
  [[nodiscard]] static bool accelerated() { return cpu_has_avx512_bf16(); }

  /// The float network (its parameters, motion scale and head).
  [[nodiscard]] const Net& float_network() const { return net_; }

  Features features(const float* patch, Workspace& ws) const {
#if LMP_X86_BF16
    if (accelerated()) return trunk<true>(patch, ws);
#endif
    return net_.features(patch, ws.net);
  }

  /// features() with the bfloat16 arithmetic computed without AVX-512, on any CPU: the reference
  /// of the vector kernels (slow).
  Features features_without_avx512(const float* patch, Workspace& ws) const { return trunk<false>(patch, ws); }

  Estimate<float> head(const Features& f, const Motion& m) const { return net_.head(f, m); }
  void head(const Features& f, std::span<const Motion> motions, std::span<Estimate<float>> out) const {
    net_.head(f, motions, out);
  }
  Estimate<float> evaluate(const float* patch, const Motion& m, Workspace& ws) const { return head(features(patch, ws), m); }

  /// evaluate() in bfloat16 arithmetic on any CPU, for reports of its accuracy: the AVX-512
  /// kernels where the CPU has them, else features_without_avx512() (slow), where evaluate()
  /// would run the float network.
  Estimate<float> evaluate_in_bf16(const float* patch, const Motion& m, Workspace& ws) const {
    return head(accelerated() ? features(patch, ws) : features_without_avx512(patch, ws), m);
  }

 private:
  template <bool vector>
  Features trunk(const float* patch, Workspace& ws) const {
    auto& t = ws.net.trunk;
    const float* params = net_.parameters().data();
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (([&] {
         const float* in = I == 0 ? patch : t.activations.data() + Trunk::activation_offsets[I == 0 ? 0 : I - 1];
         float* out = t.activations.data() + Trunk::activation_offsets[I];
         const float* p = params + Trunk::parameter_offsets[I];
#if LMP_X86_BF16
         if constexpr (vector && skipped<I>) {
           return;
         } else if constexpr (vector && fused<I>) {  // into the ReLU's output
           Bf16Conv2d<LayerAt<I>>::forward_pooled(packed_.data() + packed_offsets[I], p + LayerAt<I>::weight_count, in,
                                                  t.activations.data() + Trunk::activation_offsets[I + 2], ws.pairs.data());
           return;
         }
#endif
         if constexpr (converted<I>) {
           using Conv = Bf16Conv2d<LayerAt<I>>;
           const float* bias = p + LayerAt<I>::weight_count;
           const std::uint32_t* packed = packed_.data() + packed_offsets[I];
#if LMP_X86_BF16
           if constexpr (vector) {
             Conv::forward(packed, bias, in, out, ws.pairs.data());
             return;
           }
#endif
           Conv::forward_scalar(packed, bias, in, out, ws.pairs.data());
         } else {
           LayerAt<I>::template forward<float>(p, in, out, t.scratch.data() + Trunk::scratch_offsets[I], Mode{});
         }
       }()),
       ...);
    }(std::make_index_sequence<count>());
    return Eigen::Map<const Features>(t.output());
  }

  Net net_;
  std::vector<std::uint32_t> packed_;
};

}  // namespace lmp::nn
