// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <bit>
#include <cstdint>

// bfloat16: the upper half of an IEEE float (8 exponent bits, 7 mantissa bits), which AVX-512
// BF16 multiplies in pairs into float accumulators (vdpbf16ps: twice the FMA rate of FP32).

#if (defined(__x86_64__) || defined(_M_X64)) && (defined(__GNUC__) || defined(__clang__))
#define LMP_X86_BF16 1
#include <immintrin.h>
/// Compiles a function for AVX-512 BF16 in any build; call it only where cpu_has_avx512_bf16().
#define LMP_BF16_TARGET __attribute__((target("avx512f,avx512bw,avx512vl,avx512bf16")))
#else
#define LMP_X86_BF16 0
#endif

namespace lmp::nn {

/// The bfloat16 nearest to x (ties to even), as the hardware converts: subnormals become
/// zeros of their sign, a NaN stays a (quiet) NaN.
constexpr std::uint16_t to_bf16(float x) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
  if ((bits & 0x7F800000u) == 0) return std::uint16_t((bits >> 16) & 0x8000u);  // zero or subnormal
  if ((bits & 0x7FFFFFFFu) > 0x7F800000u) return std::uint16_t((bits >> 16) | 0x0040u);  // NaN
  return std::uint16_t((bits + 0x7FFFu + ((bits >> 16) & 1u)) >> 16);
}

constexpr float from_bf16(std::uint16_t b) { return std::bit_cast<float>(std::uint32_t(b) << 16); }

/// Two values as one 32-bit lane of a vdpbf16ps operand: `low` in the lower half.
constexpr std::uint32_t bf16_pair(float low, float high) {
  return std::uint32_t(to_bf16(low)) | (std::uint32_t(to_bf16(high)) << 16);
}

/// acc + high(a) high(b) + low(a) low(b), added in that order: one lane of vdpbf16ps. The
/// products of two bfloat16 are exact in float, so this matches the instruction bit for bit
/// (but for its flushing of subnormal sums to zero).
constexpr float bf16_pair_accumulate(float acc, std::uint32_t a, std::uint32_t b) {
  acc += from_bf16(std::uint16_t(a >> 16)) * from_bf16(std::uint16_t(b >> 16));
  return acc + from_bf16(std::uint16_t(a)) * from_bf16(std::uint16_t(b));
}

/// Whether this CPU runs AVX-512 BF16 (and the AVX-512 it needs), checked once.
inline bool cpu_has_avx512_bf16() {
#if LMP_X86_BF16
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bf16");
  return has;
#else
  return false;
#endif
}

}  // namespace lmp::nn
