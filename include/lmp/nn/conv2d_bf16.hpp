// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

#include <lmp/nn/bf16.hpp>
#include <lmp/nn/conv2d.hpp>

namespace lmp::nn {

/// A stride-1 Conv2d evaluated in bfloat16 with float accumulators (inference only): the
/// direct convolution over wide rows of Conv2d, where each vdpbf16ps multiplies 16 pixels by
/// two weights at once. The reduction over input channels and taps runs in pairs ("units"):
/// input channels 2j and 2j + 1 at the same tap, or, for a single input channel, taps kx and
/// kx + 1 of a kernel row (the odd one out paired with a zero weight). The input is rounded
/// to bfloat16 into a buffer of pairs, one 32-bit lane per pixel and unit; the weights are
/// packed once, per block of output channels, unit by unit.
template <class Conv>
struct Bf16Conv2d {
  static_assert(Conv::stride == 1, "Bf16Conv2d: the wide-row kernel needs stride 1");
  using In = typename Conv::In;
  static constexpr int channels = Conv::in_channels, K = Conv::kernel, W = In::width;
  static constexpr int plane = In::height * In::width;
  static constexpr int out_channels = Conv::Out::channels, channel_block = Conv::channel_block;
  static constexpr bool tap_pairs = channels == 1;
  static constexpr int pair_planes = tap_pairs ? 1 : (channels + 1) / 2;
  static constexpr int row_units = tap_pairs ? (K + 1) / 2 : K;  // units per kernel row
  static constexpr int units = pair_planes * K * row_units;
  static constexpr std::size_t packed_size = std::size_t(out_channels) * units;  ///< 32-bit weight pairs
  static constexpr std::size_t pairs_size = std::size_t(pair_planes) * plane;    ///< 32-bit input pairs

  /// Where unit u reads in the pair buffer, relative to the wide pixel.
  static constexpr std::array<int, units> offsets = [] {
    std::array<int, units> o{};
    for (int j = 0, u = 0; j < pair_planes; ++j) {
      for (int ky = 0; ky < K; ++ky) {
        for (int t = 0; t < row_units; ++t) o[std::size_t(u++)] = j * plane + ky * W + (tap_pairs ? 2 * t : t);
      }
    }
    return o;
  }();
  // Blocks of wide pixels ending here or before read nothing past the pair buffer.
  static constexpr int safe_end = std::min(int(pairs_size) - offsets.back(), Conv::wide_pixels);
  static_assert(safe_end > 0);

  /// Packs Conv's float weights (params: PyTorch layout) as [channel block][unit][channel].
  static void pack(const float* params, std::uint32_t* packed) {
    const auto w = [&](int o, int c, int ky, int kx) {
      return c < channels && kx < K ? params[((std::size_t(o) * channels + std::size_t(c)) * K + ky) * K + kx] : 0.0f;
    };
    for (int o = 0; o < out_channels; ++o) {
      const int block = o / channel_block, ob = o % channel_block;
      for (int j = 0, u = 0; j < pair_planes; ++j) {
        for (int ky = 0; ky < K; ++ky) {
          for (int t = 0; t < row_units; ++t, ++u) {
            const float low = tap_pairs ? w(o, 0, ky, 2 * t) : w(o, 2 * j, ky, t);
            const float high = tap_pairs ? w(o, 0, ky, 2 * t + 1) : w(o, 2 * j + 1, ky, t);
            packed[(std::size_t(block) * units + std::size_t(u)) * channel_block + std::size_t(ob)] = bf16_pair(low, high);
          }
        }
      }
    }
  }

  /// The float input (channels x plane) rounded into the pair buffer, without AVX-512.
  static void pair_input_scalar(const float* in, std::uint32_t* pairs) {
    for (int j = 0; j < pair_planes; ++j) {
      for (int p = 0; p < plane; ++p) pairs[std::size_t(j) * plane + std::size_t(p)] = pair_at(in, j, p);
    }
  }

  /// The whole layer without AVX-512 (the reference of the vector kernel, bit for bit but for
  /// subnormal sums): for each real output pixel, the bias plus every unit in order.
  static void forward_scalar(const std::uint32_t* packed, const float* bias, const float* in, float* out,
                             std::uint32_t* pairs) {
    pair_input_scalar(in, pairs);
    for (int o0 = 0; o0 < out_channels; o0 += channel_block) {
      for (int p = 0; p < Conv::wide_pixels; ++p) scalar_pixel(packed, bias, pairs, out, o0, p);
    }
  }

  /// Whether forward_pooled() applies: the pooled rows hold at least 8 outputs.
  static constexpr bool can_pool = W >= 16 && Conv::out_width / 2 >= 8;
  static constexpr int pooled_height = Conv::out_height / 2, pooled_width = Conv::out_width / 2;

#if LMP_X86_BF16
  /// The layer with AVX-512 BF16; call it only where cpu_has_avx512_bf16().
  LMP_BF16_TARGET static void forward(const std::uint32_t* packed, const float* bias, const float* in, float* out,
                                      std::uint32_t* pairs) {
    pair_input(in, pairs);
    for (int o0 = 0; o0 < out_channels; o0 += channel_block) {
      int p0 = 0;  // as Conv2d::direct: blocks of 32, of 16, a last block shifted back
      for (; p0 + 32 <= safe_end; p0 += 32) block<2>(packed, bias, pairs, out, o0, p0);
      for (; p0 + 16 <= safe_end; p0 += 16) block<1>(packed, bias, pairs, out, o0, p0);
      if (p0 < safe_end && safe_end >= 16) {
        block<1>(packed, bias, pairs, out, o0, safe_end - 16);
        p0 = safe_end;
      }
      for (; p0 < Conv::wide_pixels; ++p0) scalar_pixel(packed, bias, pairs, out, o0, p0);
    }
  }

  /// The layer, a 2 x 2 max-pool of stride 2 and a ReLU at once (the trunk's blocks): output
  /// rows 2i and 2i + 1 are computed together, 16 columns at a time, and only the pooled,
  /// rectified values stored (channels x pooled_height x pooled_width). Equal to forward()
  /// followed by the pool and the ReLU for finite values (but zeros' signs: vmaxps gives +0).
  LMP_BF16_TARGET static void forward_pooled(const std::uint32_t* packed, const float* bias, const float* in,
                                             float* out, std::uint32_t* pairs)
    requires can_pool
  {
    pair_input(in, pairs);
    constexpr int last = 2 * pooled_width - 16;  // even: a last step shifted back
    for (int o0 = 0; o0 < out_channels; o0 += channel_block) {
      for (int i = 0; i < pooled_height; ++i) {
        for (int x0 = 0;; x0 = std::min(x0 + 16, last)) {
          pooled_block(packed, bias, pairs, out, o0, i, x0);
          if (x0 == last) break;
        }
      }
    }
  }
#endif

 private:
  // The pair of unit plane j at pixel p (the second value zero past the input).
  static std::uint32_t pair_at(const float* in, int j, int p) {
    if constexpr (tap_pairs) {
      return bf16_pair(in[p], p + 1 < plane ? in[p + 1] : 0.0f);
    } else {
      const float high = 2 * j + 1 < channels ? in[std::size_t(2 * j + 1) * plane + std::size_t(p)] : 0.0f;
      return bf16_pair(in[std::size_t(2 * j) * plane + std::size_t(p)], high);
    }
  }

  static void scalar_pixel(const std::uint32_t* packed, const float* bias, const std::uint32_t* pairs, float* out,
                           int o0, int p) {
    const int y = p / W, x = p % W;
    if (x >= Conv::out_width) return;  // a discarded column
    const std::uint32_t* w = packed + std::size_t(o0 / channel_block) * units * channel_block;
    for (int ob = 0; ob < channel_block; ++ob) {
      float acc = bias[o0 + ob];
      for (int u = 0; u < units; ++u) {
        acc = bf16_pair_accumulate(acc, pairs[std::size_t(offsets[std::size_t(u)] + p)], w[std::size_t(u) * channel_block + std::size_t(ob)]);
      }
      out[(std::size_t(o0 + ob) * Conv::out_height + std::size_t(y)) * Conv::out_width + std::size_t(x)] = acc;
    }
  }

#if LMP_X86_BF16
  LMP_BF16_TARGET static __m512bh as_bf16(__m512i v) {
    __m512bh b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  }

  // 16 pixels of two planes at a time: converted together, then interleaved into pairs.
  LMP_BF16_TARGET static void pair_input(const float* in, std::uint32_t* pairs) {
    alignas(64) static constexpr std::array<std::int16_t, 32> interleave = [] {
      std::array<std::int16_t, 32> a{};
      for (int k = 0; k < 16; ++k) a[std::size_t(2 * k)] = std::int16_t(k), a[std::size_t(2 * k + 1)] = std::int16_t(16 + k);
      return a;
    }();
    const __m512i order = _mm512_load_si512(interleave.data());
    constexpr int vector_end = tap_pairs ? plane - 16 : plane - 15;  // tap pairs read one further
    for (int j = 0; j < pair_planes; ++j) {
      const float* low = in + (tap_pairs ? 0 : std::size_t(2 * j) * plane);
      const float* high = tap_pairs ? in + 1 : 2 * j + 1 < channels ? low + plane : nullptr;
      std::uint32_t* dst = pairs + std::size_t(j) * plane;
      int p = 0;
      for (; p < vector_end; p += 16) {
        const __m512 h = high ? _mm512_loadu_ps(high + p) : _mm512_setzero_ps();
        const __m512bh both = _mm512_cvtne2ps_pbh(h, _mm512_loadu_ps(low + p));  // low values in the low half
        __m512i packed;
        std::memcpy(&packed, &both, sizeof packed);
        _mm512_storeu_si512(dst + p, _mm512_permutexvar_epi16(order, packed));
      }
      for (; p < plane; ++p) dst[p] = pair_at(in, j, p);
    }
  }

  // V x 16 wide pixels from p0 of the channel block at o0.
  template <int V>
  LMP_BF16_TARGET static void block(const std::uint32_t* packed, const float* bias, const std::uint32_t* pairs,
                                    float* out, int o0, int p0) {
    const std::uint32_t* w = packed + std::size_t(o0 / channel_block) * units * channel_block;
    __m512 acc[channel_block][V];
    for (int ob = 0; ob < channel_block; ++ob) {
      for (int v = 0; v < V; ++v) acc[ob][v] = _mm512_set1_ps(bias[o0 + ob]);
    }
    for (int u = 0; u < units; ++u) {
      const std::uint32_t* src = pairs + offsets[std::size_t(u)] + p0;
      __m512bh x[V];
      for (int v = 0; v < V; ++v) x[v] = as_bf16(_mm512_loadu_si512(src + 16 * v));
      for (int ob = 0; ob < channel_block; ++ob) {
        const __m512bh wv = as_bf16(_mm512_set1_epi32(int(w[std::size_t(u) * channel_block + std::size_t(ob)])));
        for (int v = 0; v < V; ++v) acc[ob][v] = _mm512_dpbf16_ps(acc[ob][v], x[v], wv);
      }
    }
    if constexpr (Conv::out_width >= 16) {
      for (int v = 0; v < V; ++v) store(acc, v, out, o0, p0 + 16 * v);
    } else {  // a vector may span more than two rows
      float result[channel_block][16 * V];
      for (int ob = 0; ob < channel_block; ++ob) {
        for (int v = 0; v < V; ++v) _mm512_storeu_ps(result[ob] + 16 * v, acc[ob][v]);
      }
      Conv::template store_wide<16 * V>(result, out, o0, p0);
    }
  }

  // Pooled outputs x0 / 2 .. x0 / 2 + 7 of row i for the channel block at o0.
  LMP_BF16_TARGET static void pooled_block(const std::uint32_t* packed, const float* bias, const std::uint32_t* pairs,
                                           float* out, int o0, int i, int x0) {
    const std::uint32_t* w = packed + std::size_t(o0 / channel_block) * units * channel_block;
    const int p0 = 2 * i * W + x0;  // rows 2i and 2i + 1
    __m512 top[channel_block], bottom[channel_block];
    for (int ob = 0; ob < channel_block; ++ob) top[ob] = bottom[ob] = _mm512_set1_ps(bias[o0 + ob]);
    for (int u = 0; u < units; ++u) {
      const std::uint32_t* src = pairs + offsets[std::size_t(u)] + p0;
      const __m512bh a = as_bf16(_mm512_loadu_si512(src)), b = as_bf16(_mm512_loadu_si512(src + W));
      for (int ob = 0; ob < channel_block; ++ob) {
        const __m512bh wv = as_bf16(_mm512_set1_epi32(int(w[std::size_t(u) * channel_block + std::size_t(ob)])));
        top[ob] = _mm512_dpbf16_ps(top[ob], a, wv);
        bottom[ob] = _mm512_dpbf16_ps(bottom[ob], b, wv);
      }
    }
    const __m512i neighbour = _mm512_set_epi32(14, 15, 12, 13, 10, 11, 8, 9, 6, 7, 4, 5, 2, 3, 0, 1);
    const __m512i evens = _mm512_set_epi32(14, 12, 10, 8, 6, 4, 2, 0, 14, 12, 10, 8, 6, 4, 2, 0);
    constexpr __mmask16 all = 0xFFFF;  // the maskz forms: GCC 12 warns of the plain ones' undefined source
    for (int ob = 0; ob < channel_block; ++ob) {
      const __m512 rows = _mm512_maskz_max_ps(all, top[ob], bottom[ob]);
      const __m512 window = _mm512_maskz_max_ps(all, rows, _mm512_maskz_permutexvar_ps(all, neighbour, rows));
      const __m512 pooled = _mm512_maskz_max_ps(all, _mm512_maskz_permutexvar_ps(all, evens, window), _mm512_setzero_ps());
      float* dst = out + (std::size_t(o0 + ob) * pooled_height + std::size_t(i)) * pooled_width + std::size_t(x0 / 2);
      _mm512_mask_storeu_ps(dst, __mmask16(0x00FF), pooled);  // lanes 0-7
    }
  }

  // Stores vector v of every channel's accumulators: 16 wide pixels from q, which lie in at most
  // two rows. Masked stores keep the real outputs and skip the discarded columns; with
  // out_width >= 16 every address formed lies within the output.
  template <int V>
  LMP_BF16_TARGET static void store(const __m512 (&acc)[channel_block][V], int v, float* out, int o0, int q) {
    constexpr int Wo = Conv::out_width, Ho = Conv::out_height;
    const int y = q / W, x = q % W;
    const int first = std::min(16, W - x);  // lanes in row y; the rest start row y + 1
    const int kept = std::clamp(Wo - x, 0, first), next = std::min(16 - first, Wo);
    const __mmask16 in_row = __mmask16((1u << kept) - 1), in_next = __mmask16(((1u << next) - 1) << first);
    for (int ob = 0; ob < channel_block; ++ob) {
      float* row = out + (std::size_t(o0 + ob) * Ho + std::size_t(y)) * Wo;
      if (in_row) _mm512_mask_storeu_ps(row + x, in_row, acc[ob][v]);
      // Lane k at column k - first of the next row, addressed from that row's start.
      if (in_next) _mm512_mask_storeu_ps(row + Wo - first, in_next, acc[ob][v]);
    }
  }
#endif
};

}  // namespace lmp::nn
