// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

#include <lmp/error.hpp>
#include <lmp/terrain/heightmap.hpp>
#include <lmp/terrain/patch_block_avx512.hpp>
#include <lmp/terrain/patch_row_avx512.hpp>

namespace lmp {

/// A robot-centred Size x Size patch of heights, row-major (row 0 ahead of the robot).
template <int Size>
using Patch = Eigen::Matrix<float, Size, Size, Eigen::RowMajor>;

/// How a patch samples the map: its resolution (metres per pixel, independent of the map's)
/// and whether the height under the robot is subtracted (the rover setup does, paper Sec. V-A).
struct PatchGeometry {
  double resolution = 0.02;
  bool subtract_centre_height = false;
};

/// Which code samples a patch's interior: the fastest this CPU runs (AVX-512 where it has it)
/// or the scalar reference, which the tests compare it with. Both give the same heights.
enum class PatchKernel { fastest, scalar };

/// Fills `out` with the robot-centred patch for the pose (position, heading).
///
/// Pixel (i, j) is the map's bilinear, border-clamped height at
///   position + res ((s/2 - 1 - i) f + (j - s/2) n),  f = (cos h, sin h), n = (sin h, -cos h),
/// with s/2 an integer division: row 0 is ahead, the last column on the robot's right, a
/// top-down picture with the robot facing up. The robot stands on pixel (s/2 - 1, s/2), which
/// is what subtract_centre_height subtracts (the map's height at `position`). This is the
/// convention of the published Mighty Thymio network (Guzzi et al. 2020).
/// \throws lmp::Error for a non-positive resolution or a non-finite pose.
template <int Size>
void extract_patch(const Heightmap& map, const Eigen::Vector2d& position, double heading,
                   const PatchGeometry& geometry, Patch<Size>& out, [[maybe_unused]] PatchKernel kernel = PatchKernel::fastest) {
  static_assert(Size >= 1, "a patch has at least one pixel");
  if (!std::isfinite(geometry.resolution) || !(geometry.resolution > 0)) {
    throw Error("patch: resolution must be finite and positive, got " +
                std::to_string(geometry.resolution));
  }
  if (!position.allFinite() || !std::isfinite(heading)) {
    throw Error("patch: the robot pose must be finite");
  }
  // The pixel's position in grid units (columns u, rows v) is affine in (i, j).
  const double scale = geometry.resolution / map.resolution();
  const double fu = scale * std::cos(heading), fv = scale * std::sin(heading);  // forward f
  const double nu = fv, nv = -fu;                                               // right n
  const double u0 = (position.x() - map.origin().x()) / map.resolution() - 0.5;
  const double v0 = (position.y() - map.origin().y()) / map.resolution() - 0.5;
  constexpr int half = Size / 2;
  const float centre = geometry.subtract_centre_height ? map.sample_grid(u0, v0) : 0.0f;
  const auto row = [&](int i) {  // row i: pixel j lies (j - half) steps along n from its start
    const double ahead = half - 1 - i;
    return detail::PatchRow{u0 + ahead * fu, v0 + ahead * fv, nu, nv};
  };
  detail::PatchRow rows[Size];
  for (int i = 0; i < Size; ++i) rows[i] = row(i);
  const auto pixel_grid = [&](int i, int j) {  // pixel (i, j) in grid units, in the rows' order
    const detail::PatchRow& r = rows[i];
    const double step = j - half;
    return Eigen::Vector2d(r.u + step * r.du, r.v + step * r.dv);
  };
  // The pixels are an affine image of a square: if a rectangle's corners need no clamping,
  // none of its pixels does. The vector paths ask for 1e-6 cells more, against a compiler
  // fusing this corner arithmetic differently (one rounding less): a pixel on the map's last
  // row would send them outside it (the rows) or outside their window (the blocks).
  const auto corners_interior = [&](int i0, int i1, int j0, int j1, double margin) {
    for (const int i : {i0, i1}) {
      for (const int j : {j0, j1}) {
        const Eigen::Vector2d g = pixel_grid(i, j);
        if (!map.grid_interior(g.x() - margin, g.y() - margin) || !map.grid_interior(g.x() + margin, g.y() + margin)) return false;
      }
    }
    return true;
  };
  const auto clamped = [&](int i, int j) {
    const Eigen::Vector2d g = pixel_grid(i, j);
    out(i, j) = map.sample_grid(g.x(), g.y()) - centre;
  };
#if LMP_X86_PATCH_AVX512
  if (kernel == PatchKernel::fastest && detail::cpu_has_avx512() && map.rows() * map.cols() < (Eigen::Index(1) << 31)) {
    const bool well_inside = corners_interior(0, Size - 1, 0, Size - 1, 1e-6);
    // Blocks of 4 x 4 where the patch is no coarser than 1.4 map cells (on a patch across the
    // map's edge, those wholly inside), rows for the rest, the scalar path across the edge.
    const int blocks = scale <= detail::patch_block_max_scale && map.rows() >= 8 && map.cols() >= 8 ? Size / 4 : 0;
    for (int i = 0; i < 4 * blocks; i += 4) {
      for (int j = 0; j < 4 * blocks; j += 4) {
        if (well_inside || corners_interior(i, i + 3, j, j + 3, 1e-6)) {
          detail::sample_block_interior_avx512(map, rows + i, j - half, centre, Size, out.data() + i * Size + j);
        } else {
          for (int k = 0; k < 16; ++k) clamped(i + k / 4, j + k % 4);
        }
      }
    }
    for (int i = 0; i < Size; ++i) {
      const int done = i < 4 * blocks ? 4 * blocks : 0;  // pixels of row i the blocks filled
      if (done == Size) continue;
      if (well_inside) {
        detail::sample_row_interior_avx512(map, rows[i], done - half, Size - done, centre, out.data() + i * Size + done);
      } else {
        for (int j = done; j < Size; ++j) clamped(i, j);
      }
    }
    return;
  }
#endif
  if (corners_interior(0, Size - 1, 0, Size - 1, 0)) {
    for (int i = 0; i < Size; ++i) {
      for (int j = 0; j < Size; ++j) {
        const Eigen::Vector2d g = pixel_grid(i, j);
        out(i, j) = map.sample_grid_interior(g.x(), g.y()) - centre;
      }
    }
  } else {
    for (int i = 0; i < Size; ++i) {
      for (int j = 0; j < Size; ++j) clamped(i, j);
    }
  }
}

/// The robot-centred patch for the pose; see the overload that fills a patch in place.
template <int Size>
[[nodiscard]] Patch<Size> extract_patch(const Heightmap& map, const Eigen::Vector2d& position,
                                        double heading, const PatchGeometry& geometry,
                                        PatchKernel kernel = PatchKernel::fastest) {
  Patch<Size> out;
  extract_patch<Size>(map, position, heading, geometry, out, kernel);
  return out;
}

}  // namespace lmp
