// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <concepts>
#include <string>

#include <lmp/error.hpp>

namespace lmp {

/// An axis-aligned box [lower, upper] in R^N with lower < upper in every axis.
template <std::floating_point T, int N>
class Box {
 public:
  using Vector = Eigen::Matrix<T, N, 1>;

  /// \throws lmp::Error unless every bound is finite and lower < upper.
  Box(const Vector& lower, const Vector& upper) : lower_(lower), upper_(upper) {
    for (int i = 0; i < N; ++i) {
      if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || !(lower[i] < upper[i])) {
        throw Error("box bounds: axis " + std::to_string(i) + " needs finite lower < upper, got [" +
                    std::to_string(lower[i]) + ", " + std::to_string(upper[i]) + "]");
      }
    }
  }

  [[nodiscard]] const Vector& lower() const noexcept { return lower_; }
  [[nodiscard]] const Vector& upper() const noexcept { return upper_; }
  [[nodiscard]] Vector extent() const { return upper_ - lower_; }
  [[nodiscard]] bool contains(const Vector& p) const {
    return (p.array() >= lower_.array()).all() && (p.array() <= upper_.array()).all();
  }

 private:
  Vector lower_;
  Vector upper_;
};

}  // namespace lmp
