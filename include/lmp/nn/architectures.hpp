// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <array>
#include <string_view>

#include <lmp/nn/activation.hpp>
#include <lmp/nn/conv2d.hpp>
#include <lmp/nn/dropout.hpp>
#include <lmp/nn/flatten.hpp>
#include <lmp/nn/linear.hpp>
#include <lmp/nn/local_motion_net.hpp>
#include <lmp/nn/max_pool2d.hpp>
#include <lmp/nn/sequential.hpp>

namespace lmp::nn {

namespace detail {
/// conv K x K (stride 1) -> ReLU -> max-pool 2 x 2 stride 2, as types. The ReLU runs after
/// the pooling: max and ReLU commute (ReLU is monotone), so the values and gradients are
/// exactly those of the published order, at a quarter of the ReLU's work.
template <class In, int OutC, int K>
struct ConvBlock {
  using Conv = Conv2d<In, OutC, K>;
  using Pool = MaxPool2d<typename Conv::Out, 2, 2>;
  using Act = Relu<typename Pool::Out>;
  using Out = typename Pool::Out;
};
}  // namespace detail

/// The published Mighty Thymio network (Guzzi et al. 2020, supplementary code), exactly:
/// 80 x 80 patch -> 4 x [conv 2x2 -> ReLU -> max-pool 2x2] with 10, 10, 8, 6 filters
/// (80 -> 79 -> 39 -> 38 -> 19 -> 18 -> 9 -> 8 -> 4) -> flatten 96 -> fc 64 -> ReLU = features;
/// head concat(features, (v, omega)) -> 64 -> ReLU -> dropout 0.2 -> 32 -> ReLU -> success 2,
/// regression 1 (distance travelled). 13,661 parameters.
struct DiffDriveNetArch {
  static constexpr std::string_view name = "DiffDriveNet";
  static constexpr int patch_size = 80;
  static constexpr int motion_size = 2;  // (v, omega)
  using B1 = detail::ConvBlock<Shape<1, 80, 80>, 10, 2>;
  using B2 = detail::ConvBlock<B1::Out, 10, 2>;
  using B3 = detail::ConvBlock<B2::Out, 8, 2>;
  using B4 = detail::ConvBlock<B3::Out, 6, 2>;
  using Trunk = Sequential<B1::Conv, B1::Pool, B1::Act, B2::Conv, B2::Pool, B2::Act, B3::Conv, B3::Pool, B3::Act,
                           B4::Conv, B4::Pool, B4::Act, Flatten<B4::Out>, Linear<96, 64>, Relu<Shape<64>>>;
  static constexpr std::array<std::string_view, 5> trunk_names{"conv1", "conv2", "conv3", "conv4", "fc"};
  static constexpr int hidden1 = 64;
  static constexpr int hidden2 = 32;
  static constexpr int head_dropout_percent = 20;
};

namespace detail {
/// The rover's networks, after the paper's Fig. 5, with C1..C4 filters, F features and a head of
/// H1, H2: 100 x 100 patch (2 cm, centre height subtracted) -> 4 x [conv 3x3 -> ReLU -> max-pool
/// 2x2] (100 -> 98 -> 49 -> 47 -> 23 -> 21 -> 10 -> 8 -> 4) -> flatten 16 C4 -> dropout 0.2 ->
/// fc F -> ReLU = features; head concat(features, target (x forward, y left) in metres) -> H1 ->
/// ReLU -> dropout 0.2 -> H2 -> ReLU -> success 2, regression 1 (duration).
///
/// Pooling: a 2x2 max-pool after every convolution, as in the Thymio network. It quarters the
/// work of each following layer (18 MFLOP per patch for RoverNet instead of ~150 MFLOP with
/// stride-1 convolutions only), keeps the strongest response of obstacles a few centimetres wide
/// (averaging would dilute a 4 cm rail), and leaves a 4 x 4 x C4 map small enough for one dense
/// layer. The target joins the features directly, as (v, omega) does in the Thymio network,
/// instead of through its own dense layer: the head's two hidden layers model it, and a
/// planner's per-motion cost stays one small product.
template <int C1, int C2, int C3, int C4, int F, int H1 = 64, int H2 = 32>
struct RoverArchitecture {
  static constexpr int patch_size = 100;
  static constexpr int motion_size = 2;  // target (x, y) in the robot frame
  using B1 = ConvBlock<Shape<1, 100, 100>, C1, 3>;
  using B2 = ConvBlock<typename B1::Out, C2, 3>;
  using B3 = ConvBlock<typename B2::Out, C3, 3>;
  using B4 = ConvBlock<typename B3::Out, C4, 3>;
  static constexpr int flat = int(B4::Out::size);
  using Trunk = Sequential<typename B1::Conv, typename B1::Pool, typename B1::Act, typename B2::Conv,
                           typename B2::Pool, typename B2::Act, typename B3::Conv, typename B3::Pool,
                           typename B3::Act, typename B4::Conv, typename B4::Pool, typename B4::Act,
                           Flatten<typename B4::Out>, Dropout<Shape<flat>, 20>, Linear<flat, F>, Relu<Shape<F>>>;
  static constexpr std::array<std::string_view, 5> trunk_names{"conv1", "conv2", "conv3", "conv4", "fc"};
  static constexpr int hidden1 = H1;
  static constexpr int hidden2 = H2;
  static constexpr int head_dropout_percent = 20;
};
}  // namespace detail

/// The rover's network (see detail::RoverArchitecture): 16, 16, 32, 32 filters, 64 features,
/// a head of 64 and 32.
struct RoverNetArch : detail::RoverArchitecture<16, 16, 32, 32, 64> {
  static constexpr std::string_view name = "RoverNet";
};

/// A wider rover network, beyond the paper, to measure what capacity buys: 16, 32, 64, 64
/// filters and 128 features (2.4 times RoverNet's multiply-adds, most of them in conv2 and conv3),
/// RoverNet's head.
struct RoverNetWideArch : detail::RoverArchitecture<16, 32, 64, 64, 128> {
  static constexpr std::string_view name = "RoverNetWide";
};

/// RoverNet's trunk with a head of 256 and 128, beyond the paper, to measure whether the head,
/// which alone relates the terrain to the target's direction, is what limits it (a motion's
/// head costs 8 times RoverNet's, the trunk the same).
struct RoverNetBigHeadArch : detail::RoverArchitecture<16, 16, 32, 32, 64, 256, 128> {
  static constexpr std::string_view name = "RoverNetBigHead";
};

template <class T = float>
using DiffDriveNet = LocalMotionNet<DiffDriveNetArch, T>;
template <class T = float>
using RoverNet = LocalMotionNet<RoverNetArch, T>;
template <class T = float>
using RoverNetWide = LocalMotionNet<RoverNetWideArch, T>;
template <class T = float>
using RoverNetBigHead = LocalMotionNet<RoverNetBigHeadArch, T>;

}  // namespace lmp::nn
