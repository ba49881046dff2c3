// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <type_traits>
#include <vector>

#include <lmp/nn/concepts.hpp>

namespace lmp::nn {

/// 2-D convolution with a square K x K kernel, stride S and no padding ("valid"), as PyTorch's
/// nn.Conv2d: weight [OutC, InC, K, K], bias [OutC].
///
/// Forward, stride 1: a direct convolution over "wide" rows. Computing every output row at the
/// input's full width W (the last K - 1 columns are discarded) makes the input offset of each
/// kernel tap the same for all pixels, so each tap is one multiply-add of a contiguous run of
/// input into a register block of output channels x pixels, with no unfolding and no packing.
/// Backward, stride 1, is direct too: shifted dot products for the weights, and the forward
/// kernel of the transposed convolution for the input. Other strides unfold the input (im2col)
/// and multiply by the weight matrix, both ways.
template <class InShape, int OutChannels, int K, int S = 1>
struct Conv2d {
  static_assert(K >= 1 && S >= 1, "nn::Conv2d: kernel and stride must be positive");
  static_assert(InShape::height >= K && InShape::width >= K,
                "nn::Conv2d: the kernel is larger than the input");
  static constexpr int in_channels = InShape::channels;
  static constexpr int kernel = K, stride = S;
  static constexpr int out_height = (InShape::height - K) / S + 1;
  static constexpr int out_width = (InShape::width - K) / S + 1;
  static constexpr int pixels = out_height * out_width;
  static constexpr int patch = in_channels * K * K;  // unfolded rows
  using In = InShape;
  using Out = Shape<OutChannels, out_height, out_width>;
  static constexpr std::size_t weight_count = std::size_t(OutChannels) * patch;
  static constexpr std::size_t parameter_count = weight_count + OutChannels;
  // Output channels and pixels computed together by the direct kernel (held in registers).
  static constexpr int channel_block = OutChannels % 8 == 0 ? 8 : OutChannels % 6 == 0 ? 6
                                     : OutChannels % 5 == 0 ? 5 : OutChannels % 4 == 0 ? 4
                                     : OutChannels % 2 == 0 ? 2 : 1;
  static constexpr int wide_pixels = out_height * InShape::width;
  static constexpr std::size_t scratch_size = S == 1 ? 0 : std::size_t(patch) * pixels;
  static constexpr std::size_t flops = 2 * weight_count * pixels;  ///< multiply-adds x 2

  static std::vector<TensorSpec> tensors() {
    return {{"weight", {std::size_t(OutChannels), std::size_t(in_channels), std::size_t(K), std::size_t(K)}, 0},
            {"bias", {std::size_t(OutChannels)}, weight_count}};
  }

  template <class T>
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// The stride-1 forward pass over wide rows.
  template <class T>
  static void direct(const T* params, const T* in, T* out) {
    for (int o0 = 0; o0 < OutChannels; o0 += channel_block) {
      // Blocks of 32 pixels, then of 16, in registers. The pixels from safe_end on are the last
      // row's discarded columns, so a last block shifted back to end at safe_end (recomputing a
      // few pixels) finishes the plane.
      int p0 = 0;
      for (; p0 + 32 <= safe_end; p0 += 32) direct_block<32>(params, in, out, o0, p0);
      for (; p0 + 16 <= safe_end; p0 += 16) direct_block<16>(params, in, out, o0, p0);
      if (p0 < safe_end && safe_end >= 16) {
        direct_block<16>(params, in, out, o0, safe_end - 16);
      } else {
        for (; p0 < safe_end; ++p0) direct_pixel(params, in, out, o0, p0);
      }
    }
  }

  // A block of wide pixels ending here or before reads nothing past the input's end; this is
  // wide_pixels - (K - 1), the start of the last row's discarded columns.
  static constexpr int safe_end =
      int(InShape::size) - ((K - 1) * InShape::width + (K - 1) + (in_channels - 1) * InShape::height * InShape::width);

  static_assert(S != 1 || safe_end == wide_pixels - (K - 1), "Conv2d: the wide-row bounds are inconsistent");

  template <int N, class T>
  static void direct_block(const T* params, const T* in, T* out, int o0, int p0) {
    constexpr int plane = InShape::height * InShape::width;
    constexpr int W = InShape::width;
    T acc[channel_block][N];
    for (int ob = 0; ob < channel_block; ++ob) {
      for (int i = 0; i < N; ++i) acc[ob][i] = params[weight_count + std::size_t(o0 + ob)];
    }
    for (int c = 0; c < in_channels; ++c) {
      for (int ky = 0; ky < K; ++ky) {
        for (int kx = 0; kx < K; ++kx) {
          const T* src = in + c * plane + ky * W + kx + p0;
          const T* w = params + (std::size_t(o0) * in_channels + std::size_t(c)) * K * K + ky * K + kx;
          for (int ob = 0; ob < channel_block; ++ob) {
            const T wv = w[std::size_t(ob) * in_channels * K * K];
            for (int i = 0; i < N; ++i) acc[ob][i] += wv * src[i];
          }
        }
      }
    }
    store_wide<N>(acc, out, o0, p0);
  }

  /// Stores a block of wide pixels p0 .. p0 + N - 1 of channels o0 .. o0 + channel_block - 1
  /// (acc[channel][pixel]), skipping the discarded columns: the pixels that are real outputs.
  template <int N, class T>
  [[gnu::always_inline]] static inline void store_wide(const T (&acc)[channel_block][N], T* out, int o0, int p0) {
    constexpr int W = InShape::width;
    if (const int x = p0 % W; x + N <= out_width) {  // all in one row: whole-vector stores
      for (int ob = 0; ob < channel_block; ++ob) {
        T* dst = out + (std::size_t(o0 + ob) * out_height + std::size_t(p0 / W)) * out_width + std::size_t(x);
        for (int k = 0; k < N; ++k) dst[k] = acc[ob][k];
      }
      return;
    }
    for (int i = 0; i < N;) {
      const int y = (p0 + i) / W, x = (p0 + i) % W;
      const int run = std::min(N - i, W - x);
      const int keep = std::max(0, std::min(run, out_width - x));
      for (int ob = 0; ob < channel_block; ++ob) {
        T* dst = out + (std::size_t(o0 + ob) * out_height + std::size_t(y)) * out_width + std::size_t(x);
        for (int k = 0; k < keep; ++k) dst[k] = acc[ob][i + k];
      }
      i += run;
    }
  }

  template <class T>
  static void direct_pixel(const T* params, const T* in, T* out, int o0, int p) {
    constexpr int plane = InShape::height * InShape::width;
    constexpr int W = InShape::width;
    const int y = p / W, x = p % W;
    if (x >= out_width) return;  // a discarded column: its taps would leave the row
    for (int ob = 0; ob < channel_block; ++ob) {
      const std::size_t o = std::size_t(o0 + ob);
      T sum = params[weight_count + o];
      for (int c = 0; c < in_channels; ++c) {
        for (int ky = 0; ky < K; ++ky) {
          for (int kx = 0; kx < K; ++kx) {
            sum += params[((o * in_channels + std::size_t(c)) * K + ky) * K + kx] * in[c * plane + ky * W + kx + p];
          }
        }
      }
      out[(o * out_height + std::size_t(y)) * out_width + std::size_t(x)] = sum;
    }
  }

  /// cols(r = (c K + ky) K + kx, p = y Wo + x) = in(c, y S + ky, x S + kx).
  template <class T>
  static void unfold(const T* in, T* cols) {
    for (int c = 0; c < in_channels; ++c) {
      for (int ky = 0; ky < K; ++ky) {
        for (int kx = 0; kx < K; ++kx) {
          T* row = cols + std::size_t((c * K + ky) * K + kx) * pixels;
          for (int y = 0; y < out_height; ++y) {
            const T* src = in + (std::size_t(c) * In::height + std::size_t(y * S + ky)) * In::width + kx;
            T* dst = row + std::size_t(y) * out_width;
            if constexpr (S == 1) {
              std::copy(src, src + out_width, dst);
            } else {
              for (int x = 0; x < out_width; ++x) dst[x] = src[x * S];
            }
          }
        }
      }
    }
  }

  template <class T>
  static void forward(const T* params, const T* in, T* out, T* scratch, Mode) {
    if constexpr (S == 1) {
      direct(params, in, out);
    } else {
      unfold(in, scratch);
      const Eigen::Map<const Matrix<T>> w(params, OutChannels, patch);
      const Eigen::Map<const Matrix<T>> x(scratch, patch, pixels);
      Eigen::Map<Matrix<T>> y(out, OutChannels, pixels);
      y.noalias() = w * x;
      y.colwise() += Eigen::Map<const Eigen::Matrix<T, OutChannels, 1>>(params + weight_count);
    }
  }

  template <class T>
  static void backward(const T* params, const T* in, const T*, const T* grad_out, T* grad_in, T* grad_params, T*) {
    Eigen::Map<Eigen::Matrix<T, OutChannels, 1>>(grad_params + weight_count) +=
        Eigen::Map<const Matrix<T>>(grad_out, OutChannels, pixels).rowwise().sum();
    if constexpr (S == 1) {
      direct_weight_gradient(in, grad_out, grad_params);
      if (grad_in) direct_input_gradient(params, grad_out, grad_in);
    } else {
      unfolded_backward(params, in, grad_out, grad_in, grad_params);
    }
  }

  /// Stride 1: the weight gradient of tap (ky, kx) is the dot product of an output-gradient
  /// plane with the input plane shifted by the tap. Laid out at the input's width (zeros in the
  /// discarded columns), as the forward pass's wide rows, every tap is one constant offset: a
  /// dot product of two contiguous runs.
  template <class T>
  static void direct_weight_gradient(const T* in, const T* grad_out, T* grad_params) {
    constexpr int W = InShape::width;
    constexpr int plane = InShape::height * W;
    thread_local std::vector<T> wide;  // per thread, so that inference workspaces stay small
    wide.assign(std::size_t(OutChannels) * wide_pixels, T(0));
    for (int o = 0; o < OutChannels; ++o) {
      for (int y = 0; y < out_height; ++y) {
        std::copy_n(grad_out + (std::size_t(o) * out_height + y) * out_width, out_width,
                    wide.data() + std::size_t(o) * wide_pixels + std::size_t(y) * W);
      }
    }
    using Run = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>>;
    for (int o = 0; o < OutChannels; ++o) {
      const Run g(wide.data() + std::size_t(o) * wide_pixels, safe_end);  // no tap reads past the plane
      for (int c = 0; c < in_channels; ++c) {
        const T* x = in + std::size_t(c) * plane;
        T* dw = grad_params + (std::size_t(o) * in_channels + std::size_t(c)) * K * K;
        for (int ky = 0; ky < K; ++ky) {
          for (int kx = 0; kx < K; ++kx) dw[ky * K + kx] += g.dot(Run(x + ky * W + kx, safe_end));
        }
      }
    }
  }

  /// Stride 1: the input gradient is the "full" correlation of the output gradient with the
  /// kernels rotated by 180 degrees and their channels swapped, that is the valid convolution of
  /// the output gradient padded by K - 1 zeros on every side: the forward kernel of that layer.
  template <class T>
  static void direct_input_gradient(const T* params, const T* grad_out, T* grad_in) {
    constexpr int padded_height = out_height + 2 * (K - 1), padded_width = out_width + 2 * (K - 1);
    using Transposed = Conv2d<Shape<OutChannels, padded_height, padded_width>, in_channels, K>;
    static_assert(std::is_same_v<typename Transposed::Out, InShape>);
    thread_local std::vector<T> padded, rotated;
    padded.assign(Transposed::In::size, T(0));
    for (int o = 0; o < OutChannels; ++o) {
      for (int y = 0; y < out_height; ++y) {
        std::copy_n(grad_out + (std::size_t(o) * out_height + y) * out_width, out_width,
                    padded.data() + (std::size_t(o) * padded_height + y + K - 1) * padded_width + K - 1);
      }
    }
    rotated.assign(Transposed::parameter_count, T(0));  // biases zero
    for (int c = 0; c < in_channels; ++c) {
      for (int o = 0; o < OutChannels; ++o) {
        for (int t = 0; t < K * K; ++t) {
          rotated[(std::size_t(c) * OutChannels + o) * K * K + t] =
              params[(std::size_t(o) * in_channels + c) * K * K + (K * K - 1 - t)];
        }
      }
    }
    Transposed::direct(rotated.data(), padded.data(), grad_in);
  }

  /// Other strides: unfold the input (im2col), multiply, and fold the input gradient back.
  template <class T>
  static void unfolded_backward(const T* params, const T* in, const T* grad_out, T* grad_in, T* grad_params) {
    const Eigen::Map<const Matrix<T>> g(grad_out, OutChannels, pixels);
    Matrix<T> unfolded(patch, pixels);
    unfold(in, unfolded.data());
    Eigen::Map<Matrix<T>>(grad_params, OutChannels, patch).noalias() += g * unfolded.transpose();
    if (!grad_in) return;
    // The gradient of the unfolded input, folded back (col2im) by summing overlaps.
    Matrix<T> grad_cols = Eigen::Map<const Matrix<T>>(params, OutChannels, patch).transpose() * g;
    std::fill(grad_in, grad_in + In::size, T(0));
    for (int c = 0; c < in_channels; ++c) {
      for (int ky = 0; ky < K; ++ky) {
        for (int kx = 0; kx < K; ++kx) {
          const T* row = grad_cols.data() + std::size_t((c * K + ky) * K + kx) * pixels;
          for (int y = 0; y < out_height; ++y) {
            T* dst = grad_in + (std::size_t(c) * In::height + std::size_t(y * S + ky)) * In::width + kx;
            for (int x = 0; x < out_width; ++x) dst[x * S] += row[y * out_width + x];
          }
        }
      }
    }
  }
};

}  // namespace lmp::nn
