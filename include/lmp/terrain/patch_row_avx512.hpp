// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <lmp/terrain/heightmap.hpp>

// One row of a patch, sampled eight pixels at a time with AVX-512: coordinates in double (as
// the scalar path, so that the cells and weights are the same), one 64-bit gather per map row
// fetching each pixel's two neighbouring heights at once, the blend in float with separate
// multiplies and adds (no FMA), as Heightmap::sample_grid_interior does. The result equals the
// scalar path bit for bit wherever the compiler does not contract the scalar one into FMAs
// (builds for a CPU without FMA, and lmp's -march=native builds, which pass -ffp-contract=off).

#if (defined(__x86_64__) || defined(_M_X64)) && (defined(__GNUC__) || defined(__clang__))
#define LMP_X86_PATCH_AVX512 1
#include <immintrin.h>
#else
#define LMP_X86_PATCH_AVX512 0
#endif

namespace lmp::detail {

/// Whether this CPU runs AVX-512 F, DQ and VL, checked once.
inline bool cpu_has_avx512() {
#if LMP_X86_PATCH_AVX512
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                          __builtin_cpu_supports("avx512vl");
  return has;
#else
  return false;
#endif
}

/// The grid coordinates of a patch row: its pixel `step` steps from the row's start lies at
/// (u + step du, v + step dv), evaluated in this order in double by both kernels.
struct PatchRow {
  double u, v, du, dv;
};

#if LMP_X86_PATCH_AVX512
#define LMP_PATCH_AVX512_TARGET __attribute__((target("avx512f,avx512dq,avx512vl")))
namespace patch_avx512 {
// Arithmetic with explicit rounding, which GCC does not contract into FMAs (its plain vector
// operators it does, under its default -ffp-contract=fast): each step rounds as the scalar
// path's does. Masked forms with every lane set, as below.
constexpr int nearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
LMP_PATCH_AVX512_TARGET inline __m512d add(__m512d a, __m512d b) { return _mm512_maskz_add_round_pd(__mmask8(0xFF), a, b, nearest); }
LMP_PATCH_AVX512_TARGET inline __m512d sub(__m512d a, __m512d b) { return _mm512_maskz_sub_round_pd(__mmask8(0xFF), a, b, nearest); }
LMP_PATCH_AVX512_TARGET inline __m512d mul(__m512d a, __m512d b) { return _mm512_maskz_mul_round_pd(__mmask8(0xFF), a, b, nearest); }
LMP_PATCH_AVX512_TARGET inline __m512 add(__m512 a, __m512 b) { return _mm512_maskz_add_round_ps(__mmask16(0xFFFF), a, b, nearest); }
LMP_PATCH_AVX512_TARGET inline __m512 sub(__m512 a, __m512 b) { return _mm512_maskz_sub_round_ps(__mmask16(0xFFFF), a, b, nearest); }
LMP_PATCH_AVX512_TARGET inline __m512 mul(__m512 a, __m512 b) { return _mm512_maskz_mul_round_ps(__mmask16(0xFFFF), a, b, nearest); }
LMP_PATCH_AVX512_TARGET inline __m512 twice(__m256 x) { return _mm512_insertf32x8(_mm512_castps256_ps512(x), x, 1); }  // x | x
}  // namespace patch_avx512

/// out[k] = map.sample_grid_interior(row.u + (first + k) row.du, ...) - centre for k < count,
/// for rows whose every pixel is interior and maps of fewer than 2^31 cells.
/// Call only where cpu_has_avx512().
LMP_PATCH_AVX512_TARGET inline void sample_row_interior_avx512(
    const Heightmap& map, const PatchRow& row, int first, int count, float centre, float* out) {
  using patch_avx512::add, patch_avx512::sub, patch_avx512::mul, patch_avx512::twice;
  const float* heights = map.heights().data();
  const __m512d lane = _mm512_set_pd(7, 6, 5, 4, 3, 2, 1, 0);
  const __m512d u0 = _mm512_set1_pd(row.u), v0 = _mm512_set1_pd(row.v);
  const __m512d du = _mm512_set1_pd(row.du), dv = _mm512_set1_pd(row.dv);
  const __m512d cols = _mm512_set1_pd(double(map.cols()));
  const __m256i stride = _mm256_set1_epi32(int(map.cols()));
  const __m512 base = _mm512_set1_ps(centre);
  // Lanes 0-7 take the low floats of row0's pairs, 8-15 those of row1 (index 16 + n).
  const __m512i low_halves = _mm512_set_epi32(30, 28, 26, 24, 22, 20, 18, 16, 14, 12, 10, 8, 6, 4, 2, 0);
  const __m512i high_halves = _mm512_add_epi32(low_halves, _mm512_set1_epi32(1));
  // Masked forms with every lane set: GCC 12's unmasked ones warn of an undefined pass-through.
  const __mmask8 all = 0xFF;
  const __m512i zero = _mm512_setzero_si512();
  for (int k = 0; k < count; k += 8) {
    // The last block's missing lanes are masked off: they load and store nothing.
    const __mmask8 lanes = count - k >= 8 ? all : __mmask8((1u << (count - k)) - 1);
    const __m512d step = _mm512_add_pd(_mm512_set1_pd(double(first + k)), lane);  // small integers: exact
    const __m512d u = add(u0, mul(step, du)), v = add(v0, mul(step, dv));
    const __m512d c0 = _mm512_maskz_roundscale_pd(all, u, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    const __m512d r0 = _mm512_maskz_roundscale_pd(all, v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    // The cell's index is an integer below 2^31, exact in double.
    const __m256i index = _mm512_maskz_cvttpd_epi32(lanes, _mm512_add_pd(_mm512_mul_pd(r0, cols), c0));
    const __m256 fu = _mm512_maskz_cvtpd_ps(all, sub(u, c0)), fv = _mm512_maskz_cvtpd_ps(all, sub(v, r0));
    // Each 64-bit gather brings a cell's height (low half) with its right neighbour's (high).
    const __m512i row0 = _mm512_mask_i32gather_epi64(zero, lanes, index, heights, 4);
    const __m512i row1 = _mm512_mask_i32gather_epi64(zero, lanes, _mm256_add_epi32(index, stride), heights, 4);
    const __m512 cell = _mm512_castsi512_ps(_mm512_permutex2var_epi32(row0, low_halves, row1));   // h00 | h10
    const __m512 next = _mm512_castsi512_ps(_mm512_permutex2var_epi32(row0, high_halves, row1));  // h01 | h11
    const __m512 rows = add(cell, mul(twice(fu), sub(next, cell)));                    // bottom | top
    const __m512 swapped = _mm512_maskz_shuffle_f32x4(0xFFFF, rows, rows, 0x4E);  // top | bottom
    const __m512 height = add(rows, mul(twice(fv), sub(swapped, rows)));  // lanes 0-7: the heights
    _mm512_mask_storeu_ps(out + k, __mmask16(lanes), sub(height, base));
  }
}
#endif

}  // namespace lmp::detail
