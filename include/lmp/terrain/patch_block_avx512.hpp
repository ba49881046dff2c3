// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <lmp/terrain/heightmap.hpp>
#include <lmp/terrain/patch_row_avx512.hpp>

// A patch sampled in blocks of 4 x 4 pixels without gathers: the 16 pixels of a block fall in
// an 8 x 8 window of the map, which eight row loads bring into four registers, and each pixel's
// four neighbouring heights are looked up in the window by two-register permutes. On this
// project's CPU gathers bound the row kernel (patch_row_avx512.hpp); the blocks run about 1.6
// times as fast and leave it the patches coarser than 1.4 cells per pixel and the pixels past
// the last whole block. Each pixel's coordinates and blend round as in the scalar path, so the
// heights are the scalar path's bit for bit, under the row kernel's condition (no FMA
// contraction of the scalar path).

namespace lmp::detail {

/// The largest ratio of patch to map resolution the blocks take: a block then spans under 3
/// cells either way of its centre, so its pixels and their neighbours stay in the window.
inline constexpr double patch_block_max_scale = 1.4;

#if LMP_X86_PATCH_AVX512
namespace patch_block_avx512 {

/// The 64 heights of the window, rows 0-1, 2-3, 4-5 and 6-7, each row 8 cells.
struct Window {
  __m512 rows01, rows23, rows45, rows67;
};

/// low | high.
LMP_PATCH_AVX512_TARGET inline __m512i join(__m256i low, __m256i high) {
  return _mm512_inserti32x8(_mm512_castsi256_si512(low), high, 1);
}
LMP_PATCH_AVX512_TARGET inline __m512 join(__m256 low, __m256 high) {
  return _mm512_insertf32x8(_mm512_castps256_ps512(low), high, 1);
}

LMP_PATCH_AVX512_TARGET inline __m512 two_rows(const float* first, Eigen::Index cols) {
  return join(_mm256_loadu_ps(first), _mm256_loadu_ps(first + cols));
}

LMP_PATCH_AVX512_TARGET inline Window load_window(const float* corner, Eigen::Index cols) {
  return {two_rows(corner, cols), two_rows(corner + 2 * cols, cols), two_rows(corner + 4 * cols, cols),
          two_rows(corner + 6 * cols, cols)};
}

/// The height at window index 8 row + column, per lane.
LMP_PATCH_AVX512_TARGET inline __m512 look_up(const Window& w, __m512i index) {
  const __m512 top = _mm512_permutex2var_ps(w.rows01, index, w.rows23);
  const __m512 bottom = _mm512_permutex2var_ps(w.rows45, index, w.rows67);
  return _mm512_mask_blend_ps(_mm512_test_epi32_mask(index, _mm512_set1_epi32(32)), top, bottom);
}

}  // namespace patch_block_avx512

/// Writes the 4 x 4 block of pixels `first` to `first + 3` steps along rows[0] to rows[3] (the
/// block's rows, as the scalar path's PatchRow) to `out`, a patch `stride` pixels wide, less
/// `centre`. Each pixel's coordinates, cell and weights are the scalar path's,
/// computed in the same order, so the heights are too. For blocks whose every pixel is interior
/// by 1e-6 cells (the margin keeps a pixel that rounds onto a cell's edge in the window), rows
/// at most patch_block_max_scale cells apart, on maps of at least 8 x 8 cells and fewer than
/// 2^31. Call only where cpu_has_avx512().
LMP_PATCH_AVX512_TARGET inline void sample_block_interior_avx512(
    const Heightmap& map, const PatchRow* rows, int first, float centre, int stride, float* out) {
  using patch_avx512::add, patch_avx512::sub, patch_avx512::mul, patch_block_avx512::look_up;
  constexpr int to_floor = _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC;
  // Masked forms with every lane set: GCC 12's unmasked ones warn of an undefined pass-through.
  const __mmask8 all = 0xFF;
  // Two rows per register of doubles: lanes 0-3 the first's pixels, 4-7 the second's.
  const __m512d step = _mm512_add_pd(_mm512_set1_pd(double(first)), _mm512_set_pd(3, 2, 1, 0, 3, 2, 1, 0));
  const __m512d du = _mm512_set1_pd(rows[0].du), dv = _mm512_set1_pd(rows[0].dv);
  __m256 weight_u[2], weight_v[2];
  __m256i column[2], row[2];
  for (int pair = 0; pair < 2; ++pair) {
    const PatchRow &a = rows[2 * pair], &b = rows[2 * pair + 1];
    const __m512d u = add(_mm512_set_pd(b.u, b.u, b.u, b.u, a.u, a.u, a.u, a.u), mul(step, du));
    const __m512d v = add(_mm512_set_pd(b.v, b.v, b.v, b.v, a.v, a.v, a.v, a.v), mul(step, dv));
    const __m512d cu = _mm512_maskz_roundscale_pd(all, u, to_floor), cv = _mm512_maskz_roundscale_pd(all, v, to_floor);
    weight_u[pair] = _mm512_maskz_cvtpd_ps(all, sub(u, cu));
    weight_v[pair] = _mm512_maskz_cvtpd_ps(all, sub(v, cv));
    column[pair] = _mm512_maskz_cvttpd_epi32(all, cu);
    row[pair] = _mm512_maskz_cvttpd_epi32(all, cv);
  }
  // The window starts 3 cells before the cell of the block's centre (every pixel lies within
  // 2.97 cells of it either way), moved inwards at the map's edges.
  const auto cols = int(map.cols()), map_rows = int(map.rows());
  const double mid_u = 0.5 * (rows[0].u + rows[3].u) + (first + 1.5) * rows[0].du;
  const double mid_v = 0.5 * (rows[0].v + rows[3].v) + (first + 1.5) * rows[0].dv;
  const int col0 = std::clamp(int(std::floor(mid_u)) - 3, 0, cols - 8);
  const int row0 = std::clamp(int(std::floor(mid_v)) - 3, 0, map_rows - 8);
  const patch_block_avx512::Window window =
      patch_block_avx512::load_window(map.heights().data() + std::ptrdiff_t(row0) * cols + col0, cols);
  const __m512i in_window_column = _mm512_sub_epi32(patch_block_avx512::join(column[0], column[1]), _mm512_set1_epi32(col0));
  const __m512i in_window_row = _mm512_sub_epi32(patch_block_avx512::join(row[0], row[1]), _mm512_set1_epi32(row0));
  const __m512i index = _mm512_add_epi32(_mm512_maskz_slli_epi32(__mmask16(0xFFFF), in_window_row, 3), in_window_column);
  const __m512i one = _mm512_set1_epi32(1), above = _mm512_add_epi32(index, _mm512_set1_epi32(8));
  const __m512 h00 = look_up(window, index), h01 = look_up(window, _mm512_add_epi32(index, one));
  const __m512 h10 = look_up(window, above), h11 = look_up(window, _mm512_add_epi32(above, one));
  const __m512 wu = patch_block_avx512::join(weight_u[0], weight_u[1]);
  const __m512 wv = patch_block_avx512::join(weight_v[0], weight_v[1]);
  // The scalar path's blend, each step rounded alike.
  const __m512 bottom = add(h00, mul(wu, sub(h01, h00)));
  const __m512 top = add(h10, mul(wu, sub(h11, h10)));
  const __m512 height = add(bottom, mul(wv, sub(top, bottom)));
  const __m512 relative = sub(height, _mm512_set1_ps(centre));
  // Row r of the block is lanes 4r-4r+3: a masked store shifted back by 4r puts them in place.
  for (int r = 0; r < 4; ++r) _mm512_mask_storeu_ps(out + r * stride - 4 * r, __mmask16(0xFu << (4 * r)), relative);
}
#endif

}  // namespace lmp::detail
