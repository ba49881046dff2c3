// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cstdint>
#include <random>

namespace lmp {

/// The random engine every lmp component draws from; one seed fixes every choice.
using Rng = std::mt19937_64;

/// Uniform double in [0, 1) from the top 53 bits of one draw. Unlike
/// std::uniform_real_distribution, the result is the same with every standard library.
inline double uniform01(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Uniform double in [lower, upper).
inline double uniform(Rng& rng, double lower, double upper) {
  return lower + (upper - lower) * uniform01(rng);
}

/// Uniform integer in [0, n) for n > 0, by rejection (no modulo bias; portable).
inline std::uint64_t uniform_index(Rng& rng, std::uint64_t n) {
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
  std::uint64_t x = rng();
  while (x >= limit) x = rng();
  return x % n;
}

}  // namespace lmp
