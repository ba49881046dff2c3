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
// project's CPU gathers are the slow part of the row kernel (patch_row_avx512.hpp); these
// blocks run about 1.8 times as fast.
//
// Coordinates are in float relative to the block's centre cell (the centre itself in double),
// so each pixel's position is off by at most about 3e-7 cells from the scalar path's: heights
// agree within 1e-6 on maps whose neighbouring cells differ by up to 2 m, not bit for bit.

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

LMP_PATCH_AVX512_TARGET inline __m512 two_rows(const float* first, Eigen::Index cols) {
  return _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_loadu_ps(first)), _mm256_loadu_ps(first + cols), 1);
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

/// The offsets of a block's 16 pixels, lane 4 r + c for pixel (r, c), from the block's first
/// pixel (0, 0) in grid units: row i + 1 lies -f from row i, column j + 1 lies n from column j.
struct PatchBlockLanes {
  __m512 u, v;
  LMP_PATCH_AVX512_TARGET PatchBlockLanes(double fu, double fv, double nu, double nv) {
    alignas(64) float offset_u[16], offset_v[16];
    for (int lane = 0; lane < 16; ++lane) {
      // From the block's centre, so that the float offsets stay small (|offset| < 2.2 cells).
      const double down = lane / 4 - 1.5, right = lane % 4 - 1.5;
      offset_u[lane] = float(right * nu - down * fu);
      offset_v[lane] = float(right * nv - down * fv);
    }
    u = _mm512_load_ps(offset_u), v = _mm512_load_ps(offset_v);
    centre_u = 1.5 * (nu - fu), centre_v = 1.5 * (nv - fv);
  }
  double centre_u, centre_v;  // the block's centre from its first pixel
};

/// Writes the 4 x 4 block whose first pixel lies at grid (u, v) to `out`, a patch `stride`
/// pixels wide, less `centre`. For blocks whose every pixel is interior, at most
/// patch_block_max_scale cells apart, on maps of at least 8 x 8 cells and fewer than 2^31.
/// Call only where cpu_has_avx512().
LMP_PATCH_AVX512_TARGET inline void sample_block_interior_avx512(
    const Heightmap& map, const PatchBlockLanes& lanes, double u, double v, float centre, int stride, float* out) {
  using patch_block_avx512::look_up;
  constexpr int down = _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC;
  const __mmask16 all = 0xFFFF;  // masked forms: GCC 12's unmasked ones warn of an undefined pass-through
  const auto cols = int(map.cols()), rows = int(map.rows());
  const double mid_u = u + lanes.centre_u, mid_v = v + lanes.centre_v;
  const double cell_u = std::floor(mid_u), cell_v = std::floor(mid_v);
  // The window starts 3 cells before the centre's, moved inwards at the map's edges.
  const int col0 = std::clamp(int(cell_u) - 3, 0, cols - 8), row0 = std::clamp(int(cell_v) - 3, 0, rows - 8);
  const patch_block_avx512::Window window =
      patch_block_avx512::load_window(map.heights().data() + std::ptrdiff_t(row0) * cols + col0, cols);
  const __m512 pu = _mm512_add_ps(_mm512_set1_ps(float(mid_u - cell_u)), lanes.u);  // from the centre's cell
  const __m512 pv = _mm512_add_ps(_mm512_set1_ps(float(mid_v - cell_v)), lanes.v);
  const __m512 cu = _mm512_maskz_roundscale_ps(all, pu, down), cv = _mm512_maskz_roundscale_ps(all, pv, down);
  const __m512 wu = _mm512_sub_ps(pu, cu), wv = _mm512_sub_ps(pv, cv);  // bilinear weights
  const __m512i column = _mm512_add_epi32(_mm512_maskz_cvttps_epi32(all, cu), _mm512_set1_epi32(int(cell_u) - col0));
  const __m512i row = _mm512_add_epi32(_mm512_maskz_cvttps_epi32(all, cv), _mm512_set1_epi32(int(cell_v) - row0));
  const __m512i index = _mm512_add_epi32(_mm512_maskz_slli_epi32(all, row, 3), column);
  const __m512i one = _mm512_set1_epi32(1), above = _mm512_add_epi32(index, _mm512_set1_epi32(8));
  const __m512 h00 = look_up(window, index), h01 = look_up(window, _mm512_add_epi32(index, one));
  const __m512 h10 = look_up(window, above), h11 = look_up(window, _mm512_add_epi32(above, one));
  // The scalar path's blend, step for step.
  const __m512 bottom = _mm512_add_ps(h00, _mm512_mul_ps(wu, _mm512_sub_ps(h01, h00)));
  const __m512 top = _mm512_add_ps(h10, _mm512_mul_ps(wu, _mm512_sub_ps(h11, h10)));
  const __m512 height = _mm512_add_ps(bottom, _mm512_mul_ps(wv, _mm512_sub_ps(top, bottom)));
  const __m512 relative = _mm512_sub_ps(height, _mm512_set1_ps(centre));
  // Row r of the block is lanes 4r-4r+3: a masked store shifted back by 4r puts them in place.
  for (int r = 0; r < 4; ++r) _mm512_mask_storeu_ps(out + r * stride - 4 * r, __mmask16(0xFu << (4 * r)), relative);
}
#endif

}  // namespace lmp::detail
