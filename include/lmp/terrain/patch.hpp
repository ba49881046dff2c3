// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

#include <lmp/error.hpp>
#include <lmp/terrain/heightmap.hpp>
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
  // The pixels are an affine image of a square: if its corners need no clamping, none does.
  // The vector path also keeps 1e-6 cells inside, so that a compiler fusing the scalar corner
  // arithmetic differently (one rounding less) cannot send it a pixel on the last row.
  bool interior = true, well_inside = true;
  for (const int i : {0, Size - 1}) {
    for (const double step : {double(-half), double(Size - 1 - half)}) {
      const detail::PatchRow r = row(i);
      const double u = r.u + step * r.du, v = r.v + step * r.dv;
      interior = interior && map.grid_interior(u, v);
      well_inside = well_inside && map.grid_interior(u - 1e-6, v - 1e-6) && map.grid_interior(u + 1e-6, v + 1e-6);
    }
  }
#if LMP_X86_PATCH_AVX512
  if (well_inside && kernel == PatchKernel::fastest && detail::cpu_has_avx512() &&
      map.rows() * map.cols() < (Eigen::Index(1) << 31)) {
    for (int i = 0; i < Size; ++i) detail::sample_row_interior_avx512(map, row(i), -half, Size, centre, out.data() + i * Size);
    return;
  }
#endif
  const auto fill = [&](auto sample) {
    for (int i = 0; i < Size; ++i) {
      const detail::PatchRow r = row(i);
      for (int j = 0; j < Size; ++j) {
        const double step = j - half;
        out(i, j) = sample(r.u + step * r.du, r.v + step * r.dv) - centre;
      }
    }
  };
  if (interior) {
    fill([&](double u, double v) { return map.sample_grid_interior(u, v); });
  } else {
    fill([&](double u, double v) { return map.sample_grid(u, v); });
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
