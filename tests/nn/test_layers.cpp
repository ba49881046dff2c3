// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Every layer against oracles: forward against naive loops written here, backward against
// central finite differences in double precision.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include <lmp/nn/activation.hpp>
#include <lmp/nn/conv2d.hpp>
#include <lmp/nn/dropout.hpp>
#include <lmp/nn/flatten.hpp>
#include <lmp/nn/linear.hpp>
#include <lmp/nn/max_pool2d.hpp>
#include <lmp/nn/sequential.hpp>

#include "fixtures/finite_difference.hpp"

namespace nn = lmp::nn;

namespace {

std::vector<double> random_vector(std::size_t n, lmp::Rng& rng, double lo = -1, double hi = 1) {
  std::vector<double> v(n);
  for (double& x : v) x = lmp::uniform(rng, lo, hi);
  return v;
}

// Checks a layer's backward pass against central differences of loss = sum(out * r).
template <class L>
void check_gradients(std::uint64_t seed, bool training = false) {
  CAPTURE(seed);
  lmp::Rng rng(seed);
  std::vector<double> params = random_vector(L::parameter_count, rng);
  std::vector<double> in = random_vector(L::In::size, rng);
  const std::vector<double> r = random_vector(L::Out::size, rng);
  std::vector<double> out(L::Out::size), scratch(L::scratch_size);
  const std::uint64_t dropout_seed = seed + 1;
  auto loss = [&] {
    lmp::Rng masks(dropout_seed);  // the same dropout mask at every evaluation
    L::template forward<double>(params.data(), in.data(), out.data(), scratch.data(), {training, &masks});
    double sum = 0;
    for (std::size_t i = 0; i < out.size(); ++i) sum += out[i] * r[i];
    return sum;
  };
  loss();
  std::vector<double> grad_in(L::In::size), grad_params(L::parameter_count, 0.0);
  L::template backward<double>(params.data(), in.data(), out.data(), r.data(), grad_in.data(), grad_params.data(),
                               scratch.data());
  for (std::size_t k = 0; k < params.size(); ++k) {
    CAPTURE(k);
    CHECK(grad_params[k] == doctest::Approx(lmp::test::central_difference(params[k], loss)).epsilon(1e-6).scale(1.0));
  }
  for (std::size_t k = 0; k < in.size(); ++k) {
    CAPTURE(k);
    CHECK(grad_in[k] == doctest::Approx(lmp::test::central_difference(in[k], loss)).epsilon(1e-6).scale(1.0));
  }
}

// Direct convolution, the textbook formula.
template <class L>
std::vector<double> naive_conv(const std::vector<double>& params, const std::vector<double>& in, int k, int s) {
  using In = typename L::In;
  using Out = typename L::Out;
  std::vector<double> out(Out::size);
  for (int o = 0; o < Out::channels; ++o) {
    for (int y = 0; y < Out::height; ++y) {
      for (int x = 0; x < Out::width; ++x) {
        double sum = params[L::weight_count + std::size_t(o)];
        for (int c = 0; c < In::channels; ++c) {
          for (int ky = 0; ky < k; ++ky) {
            for (int kx = 0; kx < k; ++kx) {
              sum += params[std::size_t(((o * In::channels + c) * k + ky) * k + kx)] *
                     in[std::size_t((c * In::height + y * s + ky) * In::width + x * s + kx)];
            }
          }
        }
        out[std::size_t((o * Out::height + y) * Out::width + x)] = sum;
      }
    }
  }
  return out;
}

template <class L>
void check_conv_forward(int k, int s) {
  lmp::Rng rng(17);
  const auto params = random_vector(L::parameter_count, rng);
  const auto in = random_vector(L::In::size, rng);
  std::vector<double> out(L::Out::size), scratch(L::scratch_size);
  L::template forward<double>(params.data(), in.data(), out.data(), scratch.data(), {});
  const auto expected = naive_conv<L>(params, in, k, s);
  for (std::size_t i = 0; i < out.size(); ++i) CHECK(out[i] == doctest::Approx(expected[i]).epsilon(1e-12));
}

}  // namespace

TEST_CASE("conv2d: shapes follow PyTorch's valid convolution") {
  using C = nn::Conv2d<nn::Shape<1, 80, 80>, 10, 2>;
  static_assert(std::is_same_v<C::Out, nn::Shape<10, 79, 79>>);
  using S = nn::Conv2d<nn::Shape<3, 9, 8>, 4, 3, 2>;
  static_assert(std::is_same_v<S::Out, nn::Shape<4, 4, 3>>);
  static_assert(S::parameter_count == 4 * 3 * 3 * 3 + 4);
  using P = nn::MaxPool2d<nn::Shape<10, 79, 79>, 2, 2>;
  static_assert(std::is_same_v<P::Out, nn::Shape<10, 39, 39>>);  // floor, as PyTorch
  CHECK(C::tensors()[0].shape == std::vector<std::size_t>{10, 1, 2, 2});
}

TEST_CASE("conv2d forward equals the direct formula") {
  check_conv_forward<nn::Conv2d<nn::Shape<2, 7, 6>, 3, 3>>(3, 1);
  check_conv_forward<nn::Conv2d<nn::Shape<3, 9, 8>, 2, 2, 2>>(2, 2);
  check_conv_forward<nn::Conv2d<nn::Shape<1, 5, 5>, 4, 1>>(1, 1);
  // Every path of the direct kernel: 32- and 16-pixel blocks, the shifted last block, and the
  // pixel-by-pixel path of planes too small for a block; channel blocks of 8, 6, 5 and 1.
  check_conv_forward<nn::Conv2d<nn::Shape<3, 20, 17>, 16, 3>>(3, 1);
  check_conv_forward<nn::Conv2d<nn::Shape<2, 12, 9>, 6, 2>>(2, 1);
  check_conv_forward<nn::Conv2d<nn::Shape<2, 11, 10>, 10, 2>>(2, 1);
  check_conv_forward<nn::Conv2d<nn::Shape<1, 4, 4>, 2, 3>>(3, 1);
}

TEST_CASE("max-pool forward equals the direct formula") {
  using P = nn::MaxPool2d<nn::Shape<2, 7, 7>, 3, 2>;  // overlapping windows
  lmp::Rng rng(4);
  const auto in = random_vector(P::In::size, rng);
  std::vector<double> out(P::Out::size);
  P::forward<double>(nullptr, in.data(), out.data(), nullptr, {});
  for (int c = 0; c < 2; ++c) {
    for (int y = 0; y < 3; ++y) {
      for (int x = 0; x < 3; ++x) {
        double m = -1e300;
        for (int ky = 0; ky < 3; ++ky) {
          for (int kx = 0; kx < 3; ++kx) m = std::max(m, in[std::size_t((c * 7 + 2 * y + ky) * 7 + 2 * x + kx)]);
        }
        CHECK(out[std::size_t((c * 3 + y) * 3 + x)] == m);
      }
    }
  }
}

TEST_CASE("linear forward equals W x + b") {
  using L = nn::Linear<3, 2>;
  const std::vector<double> params{1, 2, 3, 4, 5, 6, 0.5, -0.5};  // W = [[1 2 3], [4 5 6]], b
  const std::vector<double> in{1, -1, 2};
  std::vector<double> out(2);
  L::forward<double>(params.data(), in.data(), out.data(), nullptr, {});
  CHECK(out[0] == doctest::Approx(1 - 2 + 6 + 0.5));
  CHECK(out[1] == doctest::Approx(4 - 5 + 12 - 0.5));
}

TEST_CASE("softmax: sums to one, is stable for huge logits, and matches the two-way formula") {
  using Sm = nn::Softmax<nn::Shape<3>>;
  const std::vector<double> in{1000, 999, -1000};
  std::vector<double> out(3);
  Sm::forward<double>(nullptr, in.data(), out.data(), nullptr, {});
  CHECK(out[0] + out[1] + out[2] == doctest::Approx(1.0));
  CHECK(out[0] == doctest::Approx(1 / (1 + std::exp(-1.0))));
  CHECK(out[2] == doctest::Approx(0.0));
  CHECK(nn::softmax2_first(2.0, 0.5) == doctest::Approx(std::exp(2.0) / (std::exp(2.0) + std::exp(0.5))));
}

TEST_CASE("dropout: identity at inference, masks and rescales in training") {
  using D = nn::Dropout<nn::Shape<10000>, 20>;
  std::vector<double> in(10000, 1.0), out(10000), mask(10000);
  D::forward<double>(nullptr, in.data(), out.data(), mask.data(), {});
  CHECK(out == in);
  lmp::Rng rng(3);
  D::forward<double>(nullptr, in.data(), out.data(), mask.data(), {true, &rng});
  int zeros = 0;
  for (double v : out) {
    CHECK((v == 0.0 || v == doctest::Approx(1.25)));
    zeros += v == 0.0;
  }
  CHECK(zeros == doctest::Approx(2000).epsilon(0.1));
}

TEST_CASE("every layer's backward pass matches central finite differences") {
  check_gradients<nn::Linear<5, 3>>(1);
  check_gradients<nn::Conv2d<nn::Shape<2, 7, 6>, 3, 3>>(2);
  check_gradients<nn::Conv2d<nn::Shape<3, 9, 8>, 2, 2, 2>>(3);
  // The direct stride-1 kernels: runs of 8 pixels with a scalar tail, blocks of the transposed
  // forward kernel, a 1 x 1 output, a 1 x 1 kernel.
  check_gradients<nn::Conv2d<nn::Shape<3, 12, 11>, 8, 3>>(10);
  check_gradients<nn::Conv2d<nn::Shape<2, 20, 19>, 6, 2>>(11);
  check_gradients<nn::Conv2d<nn::Shape<2, 3, 3>, 2, 3>>(12);
  check_gradients<nn::Conv2d<nn::Shape<3, 4, 5>, 2, 1>>(13);
  check_gradients<nn::MaxPool2d<nn::Shape<2, 7, 6>, 2, 2>>(4);
  check_gradients<nn::MaxPool2d<nn::Shape<1, 7, 7>, 3, 2>>(5);
  check_gradients<nn::Relu<nn::Shape<3, 4, 5>>>(6);
  check_gradients<nn::Flatten<nn::Shape<3, 4, 5>>>(7);
  check_gradients<nn::Dropout<nn::Shape<40>, 30>>(8, true);
  check_gradients<nn::Softmax<nn::Shape<7>>>(9);
}

TEST_CASE("sequential: offsets, forward and backward through a stack") {
  using C = nn::Conv2d<nn::Shape<1, 8, 8>, 2, 3>;            // -> 2 x 6 x 6
  using P = nn::MaxPool2d<C::Out, 2, 2>;                     // -> 2 x 3 x 3
  using Net = nn::Sequential<C, nn::Relu<C::Out>, P, nn::Flatten<P::Out>, nn::Linear<18, 4>, nn::Relu<nn::Shape<4>>,
                             nn::Linear<4, 2>>;
  static_assert(Net::parameter_count == C::parameter_count + 18 * 4 + 4 + 4 * 2 + 2);
  static_assert(std::is_same_v<Net::In, nn::Shape<1, 8, 8>>);
  static_assert(std::is_same_v<Net::Out, nn::Shape<2>>);
  lmp::Rng rng(9);
  std::vector<double> params = random_vector(Net::parameter_count, rng);
  std::vector<double> in = random_vector(64, rng);
  Net::Workspace<double> ws;
  const double r[2] = {0.7, -1.3};
  auto loss = [&] {
    Net::forward(params.data(), in.data(), ws);
    return ws.output()[0] * r[0] + ws.output()[1] * r[1];
  };
  loss();
  std::vector<double> grad_params(Net::parameter_count, 0.0), grad_in(64);
  Net::backward(params.data(), in.data(), ws, r, grad_in.data(), grad_params.data());
  for (std::size_t k = 0; k < params.size(); ++k) {
    CAPTURE(k);
    CHECK(grad_params[k] == doctest::Approx(lmp::test::central_difference(params[k], loss)).epsilon(1e-6).scale(1.0));
  }
  for (std::size_t k = 0; k < in.size(); ++k) {
    CAPTURE(k);
    CHECK(grad_in[k] == doctest::Approx(lmp::test::central_difference(in[k], loss)).epsilon(1e-6).scale(1.0));
  }
}
