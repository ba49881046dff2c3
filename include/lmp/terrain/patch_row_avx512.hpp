// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <lmp/terrain/heightmap.hpp>

// One row of a patch, sampled eight pixels at a time with AVX-512: coordinates in double (as
// the scalar path, so that the cells and weights are the same), one 64-bit gather per map row
// fetching each pixel's two neighbouring heights at once, the blend in float with separate
// multiplies and adds (no FMA), as Heightmap::sample_grid_interior does. The result equals the
// scalar path bit for bit wherever the compiler does not contract the scalar one into FMAs
// (lmp builds with -ffp-contract=off under LMP_NATIVE).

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
/// out[k] = map.sample_grid_interior(row.u + (first + k) row.du, ...) - centre for k < count,
/// for rows whose every pixel is interior and maps of fewer than 2^31 cells.
/// Call only where cpu_has_avx512().
__attribute__((target("avx512f,avx512dq,avx512vl"))) inline void sample_row_interior_avx512(
    const Heightmap& map, const PatchRow& row, int first, int count, float centre, float* out) {
  const float* heights = map.heights().data();
  const __m512d lane = _mm512_set_pd(7, 6, 5, 4, 3, 2, 1, 0);
  const __m512d u0 = _mm512_set1_pd(row.u), v0 = _mm512_set1_pd(row.v);
  const __m512d du = _mm512_set1_pd(row.du), dv = _mm512_set1_pd(row.dv);
  const __m512d cols = _mm512_set1_pd(double(map.cols()));
  const __m256i stride = _mm256_set1_epi32(int(map.cols()));
  const __m256 base = _mm256_set1_ps(centre);
  // Lanes 0-7 take the low floats of row0's pairs, 8-15 those of row1 (index 16 + n).
  const __m512i low_halves = _mm512_set_epi32(30, 28, 26, 24, 22, 20, 18, 16, 14, 12, 10, 8, 6, 4, 2, 0);
  const __m512i high_halves = _mm512_add_epi32(low_halves, _mm512_set1_epi32(1));
  // Masked forms with every lane set: GCC 12's unmasked ones warn of an undefined pass-through.
  const __mmask8 all = 0xFF;
  const __m512i zero = _mm512_setzero_si512();
  for (int k = 0; k < count; k += 8) {
    // The last block's missing lanes are masked off: they load and store nothing.
    const __mmask8 lanes = count - k >= 8 ? all : __mmask8((1u << (count - k)) - 1);
    const __m512d step = _mm512_add_pd(_mm512_set1_pd(double(first + k)), lane);
    const __m512d u = _mm512_add_pd(u0, _mm512_mul_pd(step, du));
    const __m512d v = _mm512_add_pd(v0, _mm512_mul_pd(step, dv));
    const __m512d c0 = _mm512_maskz_roundscale_pd(all, u, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    const __m512d r0 = _mm512_maskz_roundscale_pd(all, v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    // The cell's index is an integer below 2^31, exact in double.
    const __m256i index = _mm512_maskz_cvttpd_epi32(lanes, _mm512_add_pd(_mm512_mul_pd(r0, cols), c0));
    const __m256 fu = _mm512_maskz_cvtpd_ps(all, _mm512_sub_pd(u, c0));
    const __m256 fv = _mm512_maskz_cvtpd_ps(all, _mm512_sub_pd(v, r0));
    // Each 64-bit gather brings a cell's height (low half) with its right neighbour's (high).
    const __m512i row0 = _mm512_mask_i32gather_epi64(zero, lanes, index, heights, 4);
    const __m512i row1 = _mm512_mask_i32gather_epi64(zero, lanes, _mm256_add_epi32(index, stride), heights, 4);
    const __m512 cell = _mm512_castsi512_ps(_mm512_permutex2var_epi32(row0, low_halves, row1));   // h00 | h10
    const __m512 next = _mm512_castsi512_ps(_mm512_permutex2var_epi32(row0, high_halves, row1));  // h01 | h11
    const __m512 fu2 = _mm512_insertf32x8(_mm512_castps256_ps512(fu), fu, 1);
    const __m512 rows = _mm512_add_ps(cell, _mm512_mul_ps(fu2, _mm512_sub_ps(next, cell)));  // bottom | top
    const __m256 bottom = _mm512_maskz_extractf32x8_ps(all, rows, 0), top = _mm512_maskz_extractf32x8_ps(all, rows, 1);
    const __m256 height = _mm256_add_ps(bottom, _mm256_mul_ps(fv, _mm256_sub_ps(top, bottom)));
    _mm256_mask_storeu_ps(out + k, lanes, _mm256_sub_ps(height, base));
  }
}
#endif

}  // namespace lmp::detail
