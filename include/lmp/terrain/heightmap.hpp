// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <lmp/error.hpp>

namespace lmp {

/// Heights in metres on a square grid, row-major.
using HeightArray = Eigen::Array<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// A heightmap: cell H(r, c) is centred at origin + ((c + 0.5) res, (r + 0.5) res), so row 0
/// is the smallest y (world frame: x right, y up). Every height is finite.
class Heightmap {
 public:
  /// \throws lmp::Error for an empty array, a resolution that is not finite and positive, a
  /// non-finite origin or a non-finite height (the message names the first such cell).
  Heightmap(HeightArray heights, double resolution, Eigen::Vector2d origin = Eigen::Vector2d::Zero())
      : heights_(std::move(heights)), resolution_(resolution), origin_(origin) {
    if (heights_.rows() == 0 || heights_.cols() == 0) {
      throw Error("heightmap: zero-sized map (" + std::to_string(heights_.rows()) + " x " +
                  std::to_string(heights_.cols()) + " cells)");
    }
    if (!std::isfinite(resolution) || !(resolution > 0)) {
      throw Error("heightmap: resolution must be finite and positive, got " +
                  std::to_string(resolution) + " m per cell");
    }
    if (!origin.allFinite()) throw Error("heightmap: origin must be finite");
    for (Eigen::Index r = 0; r < heights_.rows(); ++r) {
      for (Eigen::Index c = 0; c < heights_.cols(); ++c) {
        if (!std::isfinite(heights_(r, c))) {
          throw Error("heightmap: height at row " + std::to_string(r) + ", column " +
                      std::to_string(c) + " is " + std::to_string(heights_(r, c)) +
                      "; heights must be finite");
        }
      }
    }
  }

  [[nodiscard]] const HeightArray& heights() const noexcept { return heights_; }
  [[nodiscard]] Eigen::Index rows() const noexcept { return heights_.rows(); }
  [[nodiscard]] Eigen::Index cols() const noexcept { return heights_.cols(); }
  [[nodiscard]] double resolution() const noexcept { return resolution_; }
  [[nodiscard]] const Eigen::Vector2d& origin() const noexcept { return origin_; }
  /// World size covered by the cells: (cols res, rows res).
  [[nodiscard]] Eigen::Vector2d extent() const {
    return {static_cast<double>(cols()) * resolution_, static_cast<double>(rows()) * resolution_};
  }
  /// True if (x, y) lies on the map (the union of its cells).
  [[nodiscard]] bool contains(double x, double y) const {
    const Eigen::Vector2d q = Eigen::Vector2d(x, y) - origin_;
    const Eigen::Vector2d e = extent();
    return q.x() >= 0 && q.y() >= 0 && q.x() <= e.x() && q.y() <= e.y();
  }
  /// The centre of cell (r, c) in the world frame.
  [[nodiscard]] Eigen::Vector2d cell_centre(Eigen::Index r, Eigen::Index c) const {
    return origin_ + resolution_ * Eigen::Vector2d(static_cast<double>(c) + 0.5,
                                                   static_cast<double>(r) + 0.5);
  }

  /// Bilinear height between cell centres; outside them, the nearest border value (clamped).
  [[nodiscard]] float height_at(double x, double y) const {
    return sample_grid((x - origin_.x()) / resolution_ - 0.5, (y - origin_.y()) / resolution_ - 0.5);
  }

  /// Bilinear sample at fractional column u and row v (cell centres at integers), clamped;
  /// a NaN coordinate samples the first row or column.
  [[nodiscard]] float sample_grid(double u, double v) const {
    const double max_u = static_cast<double>(cols() - 1);
    const double max_v = static_cast<double>(rows() - 1);
    // Written so that NaN maps to 0 as well: casting a NaN to an index is undefined behaviour.
    u = u > 0 ? (u < max_u ? u : max_u) : 0.0;
    v = v > 0 ? (v < max_v ? v : max_v) : 0.0;
    const auto c0 = static_cast<Eigen::Index>(u);  // u >= 0, so truncation is floor
    const auto r0 = static_cast<Eigen::Index>(v);
    const Eigen::Index c1 = std::min<Eigen::Index>(c0 + 1, cols() - 1);
    const Eigen::Index r1 = std::min<Eigen::Index>(r0 + 1, rows() - 1);
    const auto fu = static_cast<float>(u - static_cast<double>(c0));
    const auto fv = static_cast<float>(v - static_cast<double>(r0));
    const float bottom = heights_(r0, c0) + fu * (heights_(r0, c1) - heights_(r0, c0));
    const float top = heights_(r1, c0) + fu * (heights_(r1, c1) - heights_(r1, c0));
    return bottom + fv * (top - bottom);
  }

  /// True if sample_grid(u, v) needs no clamping: 0 <= u < cols - 1 and 0 <= v < rows - 1.
  [[nodiscard]] bool grid_interior(double u, double v) const {
    return u >= 0 && v >= 0 && u < static_cast<double>(cols() - 1) && v < static_cast<double>(rows() - 1);
  }

  /// sample_grid without clamping, for points where grid_interior(u, v) holds (the fast path
  /// of patch extraction).
  [[nodiscard]] float sample_grid_interior(double u, double v) const {
    const auto c0 = static_cast<Eigen::Index>(u);
    const auto r0 = static_cast<Eigen::Index>(v);
    const auto fu = static_cast<float>(u - static_cast<double>(c0));
    const auto fv = static_cast<float>(v - static_cast<double>(r0));
    const float* row0 = heights_.data() + r0 * cols() + c0;
    const float* row1 = row0 + cols();
    const float bottom = row0[0] + fu * (row0[1] - row0[0]);
    const float top = row1[0] + fu * (row1[1] - row1[0]);
    return bottom + fv * (top - bottom);
  }

 private:
  HeightArray heights_;
  double resolution_;
  Eigen::Vector2d origin_;
};

}  // namespace lmp
