// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>

#include <lmp/error.hpp>
#include <lmp/random.hpp>
#include <lmp/terrain/heightmap.hpp>
#include <lmp/terrain/simplex_noise.hpp>
#include <lmp/terrain/terrain_features.hpp>

namespace lmp {

/// Procedural terrain families. The first six are those of Chavez-Garcia et al., "Learning
/// ground traversability from simulations", RA-L 2018: superpositions of simplex noise at
/// several scales, combined with gradients, thresholds and shapes. The last five, beyond it, are
/// what robots meet outdoors and in built places: smooth large-scale hills, walls and curbs,
/// plateaus reached by ramps, pits with steep or gentle walls, and all of these mixed on hills.
enum class TerrainFamily { bumps, holes, slope_rocks, steps, rails, bars, hills, walls, ramps, pits, mixed };

inline constexpr std::array<std::pair<TerrainFamily, std::string_view>, 11> terrain_family_names{{
    {TerrainFamily::bumps, "bumps"},
    {TerrainFamily::holes, "holes"},
    {TerrainFamily::slope_rocks, "slope_rocks"},
    {TerrainFamily::steps, "steps"},
    {TerrainFamily::rails, "rails"},
    {TerrainFamily::bars, "bars"},
    {TerrainFamily::hills, "hills"},
    {TerrainFamily::walls, "walls"},
    {TerrainFamily::ramps, "ramps"},
    {TerrainFamily::pits, "pits"},
    {TerrainFamily::mixed, "mixed"},
}};

/// The family's name, as the command line spells it.
inline std::string_view to_string(TerrainFamily family) {
  for (const auto& [f, name] : terrain_family_names) {
    if (f == family) return name;
  }
  return "unknown";
}

/// The family with that name. \throws lmp::Error listing the valid names.
inline TerrainFamily terrain_family_from_string(std::string_view name) {
  std::string valid;
  for (const auto& [f, n] : terrain_family_names) {
    if (n == name) return f;
    valid += std::string(valid.empty() ? "" : ", ") + std::string(n);
  }
  throw Error("unknown terrain family '" + std::string(name) + "'; expected one of " + valid);
}

/// What a procedural terrain depends on; the same parameters give the same heights.
struct TerrainParameters {
  TerrainFamily family = TerrainFamily::bumps;
  double size = 10;          ///< side length in metres (the map is square)
  int cells = 500;           ///< cells per side
  double max_height = 0.5;   ///< heights span [0, max_height] metres
  std::uint64_t seed = 0;
};

namespace detail {

/// Rescales a field linearly onto [0, 1] (a flat field becomes 0).
inline void normalise(HeightArray& h) {
  const float lo = h.minCoeff(), hi = h.maxCoeff();
  h = hi > lo ? ((h - lo) / (hi - lo)).eval() : HeightArray::Zero(h.rows(), h.cols());
}

/// Evaluates f(x, y) at every cell centre of a map with origin 0.
template <class F>
HeightArray field(int cells, double resolution, F&& f) {
  HeightArray h(cells, cells);
  for (int r = 0; r < cells; ++r) {
    for (int c = 0; c < cells; ++c) {
      h(r, c) = static_cast<float>(f((c + 0.5) * resolution, (r + 0.5) * resolution));
    }
  }
  return h;
}

inline double smoothstep(double lo, double hi, double x) {
  const double t = std::clamp((x - lo) / (hi - lo), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

/// Random rectangular bars, 2-30 cm wide and 3-30 cm high in the prior work; here the height
/// is a fraction of the map's range so that max_height sets the difficulty.
inline HeightArray bars(int cells, double resolution, double size, Rng& rng, const SimplexNoise& n) {
  HeightArray h = field(cells, resolution, [&](double x, double y) {
    return 0.05 * (0.5 + 0.5 * n(x / 3.0, y / 3.0));  // a gently undulating floor
  });
  const auto count = static_cast<int>(std::lround(0.25 * size * size));  // 1 bar per 4 m^2
  for (int k = 0; k < count; ++k) {
    const double cx = uniform(rng, 0, size), cy = uniform(rng, 0, size);
    const double angle = uniform(rng, 0, std::numbers::pi);
    const double half_length = 0.5 * uniform(rng, 0.5, 3.0);
    const double half_width = 0.5 * uniform(rng, 0.02, 0.30);
    const float height = static_cast<float>(uniform(rng, 0.1, 1.0));
    const double ca = std::cos(angle), sa = std::sin(angle);
    const double reach = half_length + half_width;
    const int c0 = std::max(0, static_cast<int>((cx - reach) / resolution));
    const int c1 = std::min(cells - 1, static_cast<int>((cx + reach) / resolution));
    const int r0 = std::max(0, static_cast<int>((cy - reach) / resolution));
    const int r1 = std::min(cells - 1, static_cast<int>((cy + reach) / resolution));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        const double dx = (c + 0.5) * resolution - cx, dy = (r + 0.5) * resolution - cy;
        if (std::abs(dx * ca + dy * sa) <= half_length && std::abs(-dx * sa + dy * ca) <= half_width) {
          h(r, c) = std::max(h(r, c), height);
        }
      }
    }
  }
  return h;
}

/// How many of a feature a map of this size holds, at `per_square_metre` (at least one).
inline int feature_count(double size, double per_square_metre) {
  return std::max(1, static_cast<int>(std::lround(std::min(per_square_metre * size * size, 1e6))));
}

/// The families beyond the prior work: features (walls, curbs, ramped plateaus, pits) on ground
/// that undulates by 2 cm, or on hills for `mixed`, drawn in metres for max_height = `high`.
/// generate_terrain then rescales the map onto [0, max_height], so the sizes below hold where
/// the features span about that range (walls, pits), and shrink where they span more: in
/// `mixed`, about twice (curbs then 1.5-6 cm high, ramps 4-15 degrees).
inline HeightArray built_terrain(TerrainFamily family, const TerrainParameters& p, Rng& rng, const SimplexNoise& n,
                                 const SimplexNoise& fine) {
  const int cells = p.cells;
  const double res = p.size / cells, high = p.max_height;
  const bool mixed = family == TerrainFamily::mixed;
  HeightArray ground = field(cells, res, [&](double x, double y) {
    if (!mixed) return 0.02 * (0.5 + 0.5 * n(x / 3.0, y / 3.0));
    const double hills = 0.35 * high * (0.5 + 0.5 * n.layers<2>(x, y, {8.0, 3.0}, {0.7, 0.3}));
    const double rocks = std::max(0.0, fine.layers<2>(x, y, {0.4, 0.15}, {0.7, 0.3}) - 0.5);
    return hills + 0.5 * high * rocks;
  });
  HeightArray raised = HeightArray::Zero(cells, cells), depths = HeightArray::Zero(cells, cells);
  const auto walls = [&](int count, double lo, double hi) {
    for (int k = 0; k < count; ++k) {
      add_block(raised, res, p.size, rng, uniform(rng, 1.0, 4.0), uniform(rng, 0.1, 0.3), high * uniform(rng, lo, hi));
    }
  };
  const auto curbs = [&](int count) {  // 3-12 cm before rescaling; the rover climbs up to about 6 cm
    for (int k = 0; k < count; ++k) {
      add_block(raised, res, p.size, rng, uniform(rng, 1.0, 5.0), uniform(rng, 0.15, 0.4), std::min(high, uniform(rng, 0.03, 0.12)));
    }
  };
  const auto ramps = [&](int count, double lo, double hi) {  // 8-30 degrees before rescaling
    for (int k = 0; k < count; ++k) {
      add_ramped_plateau(raised, res, p.size, rng, high * uniform(rng, lo, hi), uniform(rng, 0.14, 0.52));
    }
  };
  const auto pits = [&](int count) {
    for (int k = 0; k < count; ++k) {
      const double radius = uniform(rng, 0.2, 0.8);
      add_pit(depths, res, p.size, rng, radius, high * uniform(rng, 0.3, 1.0), uniform(rng, 0.03, std::min(0.5, radius)));
    }
  };
  switch (family) {
    case TerrainFamily::walls:
      walls(feature_count(p.size, 0.16), 1.0, 1.0);
      curbs(feature_count(p.size, 0.32));
      break;
    case TerrainFamily::ramps:
      ramps(feature_count(p.size, 0.16), 0.3, 1.0);
      break;
    case TerrainFamily::pits:
      pits(feature_count(p.size, 0.4));
      break;
    case TerrainFamily::mixed:
    default:
      walls(feature_count(p.size, 0.06), 0.6, 1.0);
      curbs(feature_count(p.size, 0.12));
      ramps(feature_count(p.size, 0.06), 0.3, 0.6);
      pits(feature_count(p.size, 0.12));
      break;
  }
  return ground + raised - depths;
}

}  // namespace detail

/// Generates a terrain of the given family: cells x cells heights in [0, max_height] metres,
/// resolution size / cells, origin (0, 0).
/// Wavelengths are in metres, so that a family looks the same at any map size; those of the
/// prior work (0.3 to 100 periods across 10 m) correspond to 33 m down to 0.1 m.
/// \throws lmp::Error for a non-positive size, cell count or maximum height.
inline Heightmap generate_terrain(const TerrainParameters& p) {
  if (!std::isfinite(p.size) || !(p.size > 0)) {
    throw Error("terrain: size must be finite and positive, got " + std::to_string(p.size) + " m");
  }
  if (p.cells < 2 || p.cells > (1 << 15)) {
    throw Error("terrain: cells must be in [2, 32768], got " + std::to_string(p.cells));
  }
  if (!std::isfinite(p.max_height) || !(p.max_height > 0)) {
    throw Error("terrain: maximum height must be finite and positive, got " +
                std::to_string(p.max_height) + " m");
  }
  const double res = p.size / p.cells;
  Rng rng(p.seed);
  const SimplexNoise noise(rng());
  const SimplexNoise detail_noise(rng());
  HeightArray h;
  switch (p.family) {
    case TerrainFamily::bumps:  // rolling hills with smaller bumps on them
      h = detail::field(p.cells, res, [&](double x, double y) {
        return noise.layers<3>(x, y, {3.0, 1.0, 0.5}, {0.55, 0.3, 0.15});
      });
      break;
    case TerrainFamily::holes:  // flat ground with pits of several sizes
      h = detail::field(p.cells, res, [&](double x, double y) {
        const double n = noise.layers<2>(x, y, {1.5, 0.5}, {0.7, 0.3});
        return -detail::smoothstep(0.25, 0.45, n);
      });
      break;
    case TerrainFamily::slope_rocks: {  // an inclined plane with scattered rocks
      const double dir = uniform(rng, 0, 2 * std::numbers::pi);
      const double gx = std::cos(dir), gy = std::sin(dir);
      h = detail::field(p.cells, res, [&](double x, double y) {
        const double ramp = (gx * (x - p.size / 2) + gy * (y - p.size / 2)) / p.size;
        const double swell = 0.15 * noise.layers<1>(x, y, {8.0}, {1.0});
        const double rock = std::max(0.0, detail_noise.layers<2>(x, y, {0.4, 0.15}, {0.7, 0.3}) - 0.3);
        return ramp + swell + 0.8 * rock;
      });
      break;
    }
    case TerrainFamily::steps: {  // terraces: noise quantised to a few levels
      const double levels = 3 + static_cast<double>(uniform_index(rng, 4));
      h = detail::field(p.cells, res, [&](double x, double y) {
        const double n = 0.5 + 0.5 * noise.layers<2>(x, y, {4.0, 1.5}, {0.7, 0.3});
        return std::floor(n * levels) / levels + 0.01 * detail_noise(x / 0.3, y / 0.3);
      });
      break;
    }
    case TerrainFamily::rails: {  // parallel raised lines, gently bent, on undulating ground
      const double dir = uniform(rng, 0, std::numbers::pi);
      const double spacing = uniform(rng, 0.6, 1.5), width = uniform(rng, 0.04, 0.12);
      const double nx = -std::sin(dir), ny = std::cos(dir);
      h = detail::field(p.cells, res, [&](double x, double y) {
        const double across = nx * x + ny * y + 0.3 * noise(x / 4.0, y / 4.0);
        const double phase = across / spacing - std::floor(across / spacing);
        const double rail = phase * spacing < width ? 1.0 : 0.0;
        return rail + 0.1 * (0.5 + 0.5 * detail_noise(x / 2.0, y / 2.0));
      });
      break;
    }
    case TerrainFamily::bars:
      h = detail::bars(p.cells, res, p.size, rng, noise);
      break;
    case TerrainFamily::hills:  // smooth and large: slopes, not obstacles
      h = detail::field(p.cells, res, [&](double x, double y) {
        return noise.layers<3>(x, y, {12.0, 6.0, 2.5}, {0.6, 0.3, 0.1}) + 0.01 * detail_noise(x / 0.3, y / 0.3);
      });
      break;
    case TerrainFamily::walls:
    case TerrainFamily::ramps:
    case TerrainFamily::pits:
    case TerrainFamily::mixed:
      h = detail::built_terrain(p.family, p, rng, noise, detail_noise);
      break;
  }
  detail::normalise(h);
  h *= static_cast<float>(p.max_height);
  return Heightmap(std::move(h), res);
}

}  // namespace lmp
