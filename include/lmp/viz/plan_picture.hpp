// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <lmp/io/png.hpp>
#include <lmp/planner/plan.hpp>
#include <lmp/terrain/heightmap.hpp>
#include <lmp/viz/hillshade.hpp>

namespace lmp {

/// A colour for a success probability: red at 0, yellow at 0.5, green at 1.
inline std::array<double, 3> probability_colour(double p) {
  p = std::clamp(p, 0.0, 1.0);
  return p < 0.5 ? std::array{0.85, 1.7 * p, 0.1} : std::array{0.85 * (2 - 2 * p), 0.85, 0.1};
}

/// Draws on a picture of a heightmap (one pixel per cell, top row = largest y) in world
/// coordinates: lines and discs with a width in pixels.
class MapCanvas {
 public:
  MapCanvas(const Heightmap& map, Image image) : map_(map), image_(std::move(image)) {}

  [[nodiscard]] const Image& image() const { return image_; }

  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const std::array<double, 3>& rgb, double width,
            double opacity = 1) {
    const Eigen::Vector2d pa = pixel(a), pb = pixel(b);
    const int steps = std::max(1, int(std::ceil(2 * (pb - pa).norm())));
    for (int k = 0; k <= steps; ++k) disc(pa + (pb - pa) * (double(k) / steps), width / 2, rgb, opacity);
  }
  void dot(const Eigen::Vector2d& centre, double radius_pixels, const std::array<double, 3>& rgb) {
    disc(pixel(centre), radius_pixels, rgb, 1);
  }
  /// Many thin segments as a haze: each pixel takes the mean colour of the segments over it, at
  /// an opacity that grows with their number but never passes `max_opacity`, so that a dense
  /// tree tints the terrain instead of hiding it (and what is drawn over it).
  void haze(std::span<const TreeEdge<Eigen::Vector2d>> segments, double max_opacity) {
    const std::size_t pixels = std::size_t(image_.width) * std::size_t(image_.height);
    struct Cover {
      std::array<float, 3> rgb{};  ///< sum of the colours over the pixel
      std::uint32_t count = 0;
    };
    std::vector<Cover> sum(pixels);
    for (const auto& segment : segments) {
      const auto rgb = probability_colour(segment.success);
      const Eigen::Vector2d a = pixel(segment.from), b = pixel(segment.to);
      const int steps = std::max(1, int(std::ceil((b - a).lpNorm<Eigen::Infinity>())));
      for (int k = 0; k <= steps; ++k) {  // one sample per pixel step along the longer axis
        const Eigen::Vector2d q = a + (b - a) * (double(k) / steps);
        const int x = int(std::floor(q.x())), y = int(std::floor(q.y()));
        if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) continue;
        auto& cell = sum[std::size_t(y) * std::size_t(image_.width) + std::size_t(x)];
        for (std::size_t c = 0; c < 3; ++c) cell.rgb[c] += float(rgb[c]);
        ++cell.count;
      }
    }
    for (std::size_t i = 0; i < pixels; ++i) {
      if (sum[i].count == 0) continue;
      const double n = sum[i].count;
      const double opacity = max_opacity * (1 - std::exp(-n / 3));
      for (std::size_t c = 0; c < 3; ++c) {
        auto& v = image_.samples[3 * i + c];
        v = std::uint16_t(std::clamp((1 - opacity) * v + opacity * 255 * double(sum[i].rgb[c]) / n, 0.0, 255.0));
      }
    }
  }
  void circle(const Eigen::Vector2d& centre, double radius_metres, const std::array<double, 3>& rgb, double width) {
    const int steps = std::max(16, int(radius_metres / map_.resolution() * 8));
    for (int k = 0; k < steps; ++k) {
      const double a0 = 2 * M_PI * k / steps, a1 = 2 * M_PI * (k + 1) / steps;
      line(centre + radius_metres * Eigen::Vector2d(std::cos(a0), std::sin(a0)),
           centre + radius_metres * Eigen::Vector2d(std::cos(a1), std::sin(a1)), rgb, width);
    }
  }

 private:
  // Continuous pixel coordinates (column, row from the top) of a world point.
  [[nodiscard]] Eigen::Vector2d pixel(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d cell = (p - map_.origin()) / map_.resolution();
    return {cell.x(), double(image_.height) - cell.y()};
  }
  void disc(const Eigen::Vector2d& c, double radius, const std::array<double, 3>& rgb, double opacity) {
    const double r = std::max(radius, 0.5);
    for (int y = int(std::floor(c.y() - r)); y <= int(std::ceil(c.y() + r)); ++y) {
      for (int x = int(std::floor(c.x() - r)); x <= int(std::ceil(c.x() + r)); ++x) {
        if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) continue;
        if ((Eigen::Vector2d(x + 0.5, y + 0.5) - c).norm() > r) continue;
        const std::size_t i = (std::size_t(y) * std::size_t(image_.width) + std::size_t(x)) * 3;
        for (int k = 0; k < 3; ++k) {
          auto& s = image_.samples[i + std::size_t(k)];
          s = std::uint16_t(std::clamp((1 - opacity) * s + opacity * 255 * rgb[std::size_t(k)], 0.0, 255.0));
        }
      }
    }
  }

  const Heightmap& map_;
  Image image_;
};

/// The picture of a plan: the hill-shaded terrain, the planner's tree as a faint haze coloured by
/// its edges' success probabilities, the path bold (outlined, coloured likewise), the start as
/// a blue disc and the goal region as a magenta ring around a dot. Positions only, in world (x, y).
inline Image plan_picture(const Heightmap& map, std::span<const TreeEdge<Eigen::Vector2d>> tree,
                          std::span<const Eigen::Vector2d> path,
                   std::span<const double> path_success, const Eigen::Vector2d& goal, double goal_tolerance) {
  MapCanvas canvas(map, hillshade(map));
  const double scale = std::max(1.0, double(std::max(map.rows(), map.cols())) / 500);  // line widths for big maps
  canvas.haze(tree, 0.45);
  constexpr std::array<double, 3> white{1, 1, 1}, black{0, 0, 0}, magenta{0.85, 0.1, 0.85};
  for (std::size_t i = 0; i + 1 < path.size(); ++i) canvas.line(path[i], path[i + 1], white, 7 * scale);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) canvas.line(path[i], path[i + 1], black, 5 * scale);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    canvas.line(path[i], path[i + 1], probability_colour(path_success[i]), 3 * scale);
  }
  canvas.circle(goal, goal_tolerance, white, 4 * scale);
  canvas.circle(goal, goal_tolerance, magenta, 2.5 * scale);
  canvas.dot(goal, 3 * scale, magenta);
  if (!path.empty()) {
    canvas.dot(path.front(), 7 * scale, white);
    canvas.dot(path.front(), 5.5 * scale, {0.1, 0.3, 0.9});
  }
  return canvas.image();
}

}  // namespace lmp
