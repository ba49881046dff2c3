// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <lmp/io/png.hpp>
#include <lmp/terrain/heightmap.hpp>

namespace lmp {

/// How a heightmap is drawn: colour by height, shaded by a light from the north-west.
struct HillshadeStyle {
  double light_azimuth = 315;   ///< degrees clockwise from north (up), as in GIS tools
  double light_altitude = 45;   ///< degrees above the horizon
  double ambient = 0.35;        ///< brightness of fully shaded slopes
};

namespace detail {
/// A colour ramp for heights: low green, brown, high near white.
inline std::array<double, 3> height_colour(double t) {
  static constexpr std::array<std::array<double, 3>, 4> stops{{
      {0.20, 0.45, 0.25}, {0.55, 0.60, 0.30}, {0.55, 0.40, 0.25}, {0.95, 0.93, 0.90}}};
  t = std::clamp(t, 0.0, 1.0) * 3;
  const auto k = std::min<std::size_t>(static_cast<std::size_t>(t), 2);
  const double f = t - static_cast<double>(k);
  std::array<double, 3> rgb{};
  for (int i = 0; i < 3; ++i) rgb[i] = stops[k][i] + f * (stops[k + 1][i] - stops[k][i]);
  return rgb;
}
}  // namespace detail

/// A top-down RGB picture of the heightmap, one pixel per cell, top row = largest y.
inline Image hillshade(const Heightmap& map, const HillshadeStyle& style = {}) {
  const auto& h = map.heights();
  const float lo = h.minCoeff(), hi = h.maxCoeff();
  const double span = hi > lo ? hi - lo : 1.0;
  const double az = (90 - style.light_azimuth) * std::numbers::pi / 180;  // to world angle
  const double alt = style.light_altitude * std::numbers::pi / 180;
  const Eigen::Vector3d light(std::cos(alt) * std::cos(az), std::cos(alt) * std::sin(az),
                              std::sin(alt));
  const Eigen::Index rows = map.rows(), cols = map.cols();
  Image image{static_cast<int>(cols), static_cast<int>(rows), 3, 8, {}};
  image.samples.resize(std::size_t(rows * cols * 3));
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < cols; ++c) {
      // Central differences (one-sided at the border) give the slope in metres per metre.
      const Eigen::Index c0 = std::max<Eigen::Index>(c - 1, 0), c1 = std::min(c + 1, cols - 1);
      const Eigen::Index r0 = std::max<Eigen::Index>(r - 1, 0), r1 = std::min(r + 1, rows - 1);
      const double dzdx = c1 > c0 ? (h(r, c1) - h(r, c0)) / (double(c1 - c0) * map.resolution()) : 0;
      const double dzdy = r1 > r0 ? (h(r1, c) - h(r0, c)) / (double(r1 - r0) * map.resolution()) : 0;
      const Eigen::Vector3d normal = Eigen::Vector3d(-dzdx, -dzdy, 1).normalized();
      const double lit = std::max(0.0, normal.dot(light)) / std::sin(alt);  // 1 on flat ground
      const double shade = std::clamp(style.ambient + (1 - style.ambient) * lit, 0.0, 1.2);
      const auto rgb = detail::height_colour((h(r, c) - lo) / span);
      const std::size_t pixel = std::size_t((rows - 1 - r) * cols + c) * 3;
      for (int i = 0; i < 3; ++i) {
        image.samples[pixel + std::size_t(i)] =
            static_cast<std::uint16_t>(std::clamp(255.0 * rgb[i] * shade, 0.0, 255.0));
      }
    }
  }
  return image;
}

}  // namespace lmp
