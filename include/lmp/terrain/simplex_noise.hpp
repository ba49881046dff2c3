// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

#include <lmp/random.hpp>

namespace lmp {

/// 2-D simplex noise (Perlin 2001, in the formulation of Gustavson 2005): smooth, values in
/// about [-1, 1], one feature per unit of its coordinates. The gradient permutation comes
/// from the seed through lmp's portable random helpers, so a seed gives the same noise on
/// every platform.
class SimplexNoise {
 public:
  explicit SimplexNoise(std::uint64_t seed) {
    std::array<std::uint8_t, 256> p{};
    std::iota(p.begin(), p.end(), std::uint8_t{0});
    Rng rng(seed);
    for (std::size_t i = p.size() - 1; i > 0; --i) {  // Fisher-Yates, portable
      std::swap(p[i], p[uniform_index(rng, i + 1)]);
    }
    for (std::size_t i = 0; i < 512; ++i) perm_[i] = p[i & 255];
  }

  /// The noise at (x, y).
  [[nodiscard]] double operator()(double x, double y) const {
    constexpr double f2 = 0.36602540378443864676;  // (sqrt(3) - 1) / 2: skew to the simplex grid
    constexpr double g2 = 0.21132486540518711775;  // (3 - sqrt(3)) / 6: and back
    const double s = (x + y) * f2;
    const double i = std::floor(x + s);
    const double j = std::floor(y + s);
    const double t = (i + j) * g2;
    const double x0 = x - (i - t), y0 = y - (j - t);
    const int i1 = x0 > y0 ? 1 : 0;  // which triangle of the skewed cell
    const int j1 = 1 - i1;
    const double x1 = x0 - i1 + g2, y1 = y0 - j1 + g2;
    const double x2 = x0 - 1 + 2 * g2, y2 = y0 - 1 + 2 * g2;
    // Lattice indices modulo 256 (a double's floor fits in int64 for any map coordinate).
    const int ii = static_cast<int>(static_cast<std::int64_t>(i) & 255);
    const int jj = static_cast<int>(static_cast<std::int64_t>(j) & 255);
    return 70.0 * (corner(x0, y0, perm_[ii + perm_[jj]]) +
                   corner(x1, y1, perm_[ii + i1 + perm_[jj + j1]]) +
                   corner(x2, y2, perm_[ii + 1 + perm_[jj + 1]]));
  }

  /// The sum of octaves at wavelengths[k] (metres) weighted by weights[k], normalised by
  /// the sum of the weights.
  template <std::size_t N>
  [[nodiscard]] double layers(double x, double y, const std::array<double, N>& wavelengths,
                              const std::array<double, N>& weights) const {
    double sum = 0, total = 0;
    for (std::size_t k = 0; k < N; ++k) {
      // Shift each octave so that octaves do not share the lattice origin.
      const double offset = 17.31 * static_cast<double>(k);
      sum += weights[k] * (*this)(x / wavelengths[k] + offset, y / wavelengths[k] - offset);
      total += weights[k];
    }
    return sum / total;
  }

 private:
  static double corner(double x, double y, std::uint8_t hash) {
    const double t = 0.5 - x * x - y * y;
    if (t <= 0) return 0;
    // Eight gradient directions: (+-1, +-2) and (+-2, +-1), as in Gustavson's 2-D variant.
    const double gx = (hash & 1) ? 1.0 : 2.0;
    const double gy = (hash & 1) ? 2.0 : 1.0;
    const double dot = ((hash & 2) ? -gx : gx) * x + ((hash & 4) ? -gy : gy) * y;
    const double t2 = t * t;
    return t2 * t2 * dot * 0.5;
  }

  std::array<std::uint8_t, 512> perm_{};
};

}  // namespace lmp
