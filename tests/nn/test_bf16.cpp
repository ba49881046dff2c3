// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <lmp/nn/architectures.hpp>
#include <lmp/nn/bf16_net.hpp>
#include <lmp/random.hpp>

namespace {

#if LMP_X86_BF16
// The hardware's conversion of 32 floats (an oracle for to_bf16).
LMP_BF16_TARGET void hardware_bf16(const float* x, std::uint16_t* out) {
  const __m512bh b = _mm512_cvtne2ps_pbh(_mm512_loadu_ps(x + 16), _mm512_loadu_ps(x));
  std::memcpy(out, &b, 64);
}
#endif

// The convolution in double of inputs and weights first rounded to bfloat16: what the bfloat16
// kernels compute, but for the order and precision of their float sums.
template <class Conv>
std::vector<double> rounded_convolution(const std::vector<float>& params, const std::vector<float>& in) {
  using In = typename Conv::In;
  constexpr int C = Conv::in_channels, K = Conv::kernel, Ho = Conv::out_height, Wo = Conv::out_width;
  const auto r = [](float v) { return double(lmp::nn::from_bf16(lmp::nn::to_bf16(v))); };
  std::vector<double> out(Conv::Out::size);
  for (int o = 0; o < Conv::Out::channels; ++o) {
    for (int y = 0; y < Ho; ++y) {
      for (int x = 0; x < Wo; ++x) {
        double sum = params[Conv::weight_count + std::size_t(o)];
        for (int c = 0; c < C; ++c) {
          for (int ky = 0; ky < K; ++ky) {
            for (int kx = 0; kx < K; ++kx) {
              sum += r(params[((std::size_t(o) * C + c) * K + ky) * K + kx]) *
                     r(in[(std::size_t(c) * In::height + y + ky) * In::width + x + kx]);
            }
          }
        }
        out[(std::size_t(o) * Ho + y) * Wo + x] = sum;
      }
    }
  }
  return out;
}

template <class Conv>
void check_layer(std::uint64_t seed) {
  using B = lmp::nn::Bf16Conv2d<Conv>;
  lmp::Rng rng(seed);
  std::vector<float> params(Conv::parameter_count), in(Conv::In::size), out(Conv::Out::size), scalar(Conv::Out::size);
  for (auto& p : params) p = float(lmp::uniform(rng, -0.5, 0.5));
  for (auto& v : in) v = float(lmp::uniform(rng, 0, 1));
  std::vector<std::uint32_t> packed(B::packed_size), pairs(B::pairs_size);
  B::pack(params.data(), packed.data());
  const float* bias = params.data() + Conv::weight_count;
  B::forward_scalar(packed.data(), bias, in.data(), scalar.data(), pairs.data());
  const auto expected = rounded_convolution<Conv>(params, in);
  std::vector<float> fp32(Conv::Out::size);
  Conv::forward(params.data(), in.data(), fp32.data(), static_cast<float*>(nullptr), {});
  double worst = 0, worst_fp32 = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    worst = std::max(worst, std::abs(double(scalar[i]) - expected[i]));
    worst_fp32 = std::max(worst_fp32, std::abs(double(fp32[i]) - expected[i]));
  }
  CHECK(worst < 1e-5);      // float sums of exact products
  CHECK(worst_fp32 > 1e-4);  // bfloat16 rounding is visible: the check above can fail
  CHECK(worst_fp32 < 0.1);
#if LMP_X86_BF16
  if (lmp::nn::cpu_has_avx512_bf16()) {
    B::forward(packed.data(), bias, in.data(), out.data(), pairs.data());
    CHECK(std::memcmp(out.data(), scalar.data(), out.size() * sizeof(float)) == 0);  // bit for bit
  }
#endif
}

}  // namespace

TEST_CASE("bf16: rounding to nearest, ties to even, as the hardware converts") {
  using lmp::nn::from_bf16;
  using lmp::nn::to_bf16;
  CHECK(to_bf16(1.0f) == 0x3F80);
  CHECK(to_bf16(-2.0f) == 0xC000);
  CHECK(from_bf16(to_bf16(1.0f + 0x1p-8f)) == 1.0f);                  // a tie: to the even 1.0
  CHECK(from_bf16(to_bf16(1.0f + 3 * 0x1p-8f)) == 1.0f + 0x1p-6f);    // a tie: up to the even one
  CHECK(from_bf16(to_bf16(1.0f + 0x1p-8f + 0x1p-20f)) == 1.0f + 0x1p-7f);  // above the tie
  CHECK(std::isnan(from_bf16(to_bf16(std::numeric_limits<float>::quiet_NaN()))));
  CHECK(from_bf16(to_bf16(std::numeric_limits<float>::infinity())) == std::numeric_limits<float>::infinity());
  CHECK(to_bf16(1e-40f) == 0);  // subnormals flush to zero
  CHECK(from_bf16(to_bf16(3.4e38f)) == std::numeric_limits<float>::infinity());  // past the largest, 3.39e38
#if LMP_X86_BF16
  if (lmp::nn::cpu_has_avx512_bf16()) {
    lmp::Rng rng(3);
    int mismatches = 0;
    for (int k = 0; k < 2000; ++k) {
      float x[32];
      std::uint16_t hw[32];
      for (auto& v : x) v = std::bit_cast<float>(std::uint32_t(rng()));  // any bits: NaNs, subnormals, infinities
      hardware_bf16(x, hw);
      for (int i = 0; i < 32; ++i) {
        const bool both_nan = std::isnan(x[i]) && std::isnan(from_bf16(hw[i])) && std::isnan(from_bf16(to_bf16(x[i])));
        mismatches += !both_nan && hw[i] != to_bf16(x[i]);
      }
    }
    CHECK(mismatches == 0);
  } else {
    MESSAGE("this CPU lacks AVX-512 BF16: the hardware comparisons are not run");
  }
#endif
}

TEST_CASE("bf16 convolution: the rounded inputs' exact convolution, and the vector kernel bit for bit") {
  using lmp::nn::Conv2d;
  using lmp::nn::Shape;
  SUBCASE("one channel, 2 x 2 (taps paired along rows)") { check_layer<Conv2d<Shape<1, 20, 23>, 10, 2>>(1); }
  SUBCASE("one channel, 3 x 3 (an odd tap paired with zero)") { check_layer<Conv2d<Shape<1, 30, 30>, 16, 3>>(2); }
  SUBCASE("16 channels, 3 x 3") { check_layer<Conv2d<Shape<16, 23, 23>, 32, 3>>(3); }
  SUBCASE("odd channels, small planes, blocks of 5") { check_layer<Conv2d<Shape<3, 9, 9>, 10, 2>>(4); }
  SUBCASE("a plane narrower than a vector: vectors span several rows") {
    using Conv = Conv2d<Shape<6, 9, 4>, 6, 2>;
    static_assert(lmp::nn::Bf16Conv2d<Conv>::safe_end >= 16);  // the vector kernel runs
    check_layer<Conv>(5);
  }
}

namespace {
// forward_pooled() against forward_scalar(), the float max-pool and the ReLU, into an output
// filled with NaN so that a value it fails to write shows.
template <class Conv>
void check_pooled(std::uint64_t seed) {
  using B = lmp::nn::Bf16Conv2d<Conv>;
  using Pool = lmp::nn::MaxPool2d<typename Conv::Out, 2, 2>;
  static_assert(B::can_pool);
  lmp::Rng rng(seed);
  std::vector<float> params(Conv::parameter_count), in(Conv::In::size), conv(Conv::Out::size), pooled(Pool::Out::size),
      expected(Pool::Out::size), fused(Pool::Out::size, std::numeric_limits<float>::quiet_NaN());
  for (auto& p : params) p = float(lmp::uniform(rng, -0.5, 0.5));
  for (auto& v : in) v = float(lmp::uniform(rng, -0.5, 1));
  std::vector<std::uint32_t> packed(B::packed_size), pairs(B::pairs_size);
  B::pack(params.data(), packed.data());
  const float* bias = params.data() + Conv::weight_count;
  B::forward_scalar(packed.data(), bias, in.data(), conv.data(), pairs.data());
  Pool::forward(static_cast<const float*>(nullptr), conv.data(), pooled.data(), static_cast<float*>(nullptr), {});
  lmp::nn::Relu<typename Pool::Out>::forward(static_cast<const float*>(nullptr), pooled.data(), expected.data(),
                                               static_cast<float*>(nullptr), {});
  B::forward_pooled(packed.data(), bias, in.data(), fused.data(), pairs.data());
  int wrong = 0;
  for (std::size_t i = 0; i < fused.size(); ++i) wrong += !(fused[i] == expected[i]);  // NaN counts as wrong
  CHECK(wrong == 0);
}
}  // namespace

TEST_CASE("bf16 convolution with its max-pool and ReLU fused: every pooled value, as unfused") {
  if (!lmp::nn::cpu_has_avx512_bf16()) {
    MESSAGE("this CPU lacks AVX-512 BF16: the fused kernel is not run");
    return;
  }
  using lmp::nn::Conv2d;
  using lmp::nn::Shape;
#if LMP_X86_BF16
  SUBCASE("RoverNet's conv1 (one channel, 3 x 3)") { check_pooled<Conv2d<Shape<1, 100, 100>, 16, 3>>(11); }
  SUBCASE("DiffDriveNet's conv1 (one channel, 2 x 2: 79 outputs, odd)") { check_pooled<Conv2d<Shape<1, 80, 80>, 10, 2>>(12); }
  SUBCASE("8 pooled columns exactly, odd channels") { check_pooled<Conv2d<Shape<3, 18, 18>, 6, 3>>(13); }
  SUBCASE("pooled columns not a multiple of 8, odd rows") { check_pooled<Conv2d<Shape<16, 24, 23>, 8, 3>>(14); }
#endif
}

namespace {
// The bfloat16 network against the float one and against its own scalar reference, the fast
// run into a workspace filled with NaN (so that an activation it fails to write shows).
template <class Net>
void check_network(std::uint64_t seed, float input_scale) {
  Net net;
  lmp::Rng rng(seed);
  for (auto& p : net.parameters()) p = float(lmp::uniform(rng, -0.1, 0.1));
  const lmp::nn::Bf16Net<Net> bf16(net);
  typename Net::Workspace ws;
  typename lmp::nn::Bf16Net<Net>::Workspace scalar_ws, fast_ws;
  for (auto& v : fast_ws.net.trunk.activations) v = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> patch(Net::patch_values);
  for (auto& v : patch) v = float(lmp::uniform(rng, -1, 1)) * input_scale;
  const typename Net::Features f = net.features(patch.data(), ws);
  const typename Net::Features scalar = bf16.features_without_avx512(patch.data(), scalar_ws);
  const typename Net::Features fast = bf16.features(patch.data(), fast_ws);
  CHECK((scalar - f).cwiseAbs().maxCoeff() <= 0.02 * f.cwiseAbs().maxCoeff());
  CHECK((scalar - f).cwiseAbs().maxCoeff() > 0);
  REQUIRE(fast.allFinite());
  if (lmp::nn::Bf16Net<Net>::accelerated()) {
    CHECK((fast - scalar).cwiseAbs().maxCoeff() == 0);
  } else {
    CHECK((fast - f).cwiseAbs().maxCoeff() == 0);  // the float network
  }
  const typename Net::Motion m(0.3f, -0.1f);
  CHECK(bf16.evaluate(patch.data(), m, fast_ws).success ==
        doctest::Approx(double(net.evaluate(patch.data(), m, ws).success)).epsilon(0.02));
  // evaluate_in_bf16: the bf16 arithmetic on any CPU, the float network's never.
  const auto reduced = bf16.evaluate_in_bf16(patch.data(), m, fast_ws);
  const auto reference = bf16.head(scalar, m);
  CHECK(reduced.success == reference.success);
  CHECK(reduced.regression == reference.regression);
  CHECK(reduced.success != net.evaluate(patch.data(), m, ws).success);
}
}  // namespace

TEST_CASE("bf16 network: features close to float, the vector trunk equal to the scalar one") {
  SUBCASE("RoverNet") { check_network<lmp::nn::RoverNet<float>>(7, 0.2f); }
  SUBCASE("DiffDriveNet") { check_network<lmp::nn::DiffDriveNet<float>>(8, 0.1f); }
  SUBCASE("RoverNetWide") { check_network<lmp::nn::RoverNetWide<float>>(9, 0.2f); }  // 32 and 64 channels
}
