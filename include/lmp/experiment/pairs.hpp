// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/io/png.hpp>
#include <lmp/random.hpp>
#include <lmp/terrain/heightmap.hpp>

namespace lmp::experiment {

/// Where an experiment may put starts and goals: one flag per map cell, row 0 the smallest y
/// (as the heightmap).
struct Mask {
  Eigen::Index rows = 0, cols = 0;
  std::vector<bool> allowed;

  [[nodiscard]] bool at(Eigen::Index row, Eigen::Index col) const { return allowed[std::size_t(row * cols + col)]; }
};

/// The centre of cell (row, col) of the map.
inline Eigen::Vector2d cell_centre(const Heightmap& map, Eigen::Index row, Eigen::Index col) {
  return map.origin() + map.resolution() * Eigen::Vector2d(double(col) + 0.5, double(row) + 0.5);
}

/// Every cell whose centre lies at least `margin` inside the map.
inline Mask inside_margin(const Heightmap& map, double margin) {
  Mask m{map.rows(), map.cols(), std::vector<bool>(std::size_t(map.rows() * map.cols()))};
  const Eigen::Vector2d lo = map.origin() + Eigen::Vector2d::Constant(margin);
  const Eigen::Vector2d hi = map.origin() + map.extent() - Eigen::Vector2d::Constant(margin);
  for (Eigen::Index r = 0; r < map.rows(); ++r) {
    for (Eigen::Index c = 0; c < map.cols(); ++c) {
      const Eigen::Vector2d p = cell_centre(map, r, c);
      m.allowed[std::size_t(r * map.cols() + c)] = (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
    }
  }
  return m;
}

/// Keeps only the cells whose pixel in `image` is not zero (first channel; the image's top row
/// is the map's largest y, as a picture of the map). \throws lmp::Error unless the image has
/// the map's size.
inline Mask restricted(Mask mask, const Image& image, const std::string& name) {
  if (image.width != mask.cols || image.height != mask.rows) {
    throw Error(name + " is " + std::to_string(image.width) + " x " + std::to_string(image.height) + " pixels, the map " +
                std::to_string(mask.cols) + " x " + std::to_string(mask.rows) + " cells: they must match");
  }
  for (Eigen::Index r = 0; r < mask.rows; ++r) {
    for (Eigen::Index c = 0; c < mask.cols; ++c) {
      const std::size_t pixel = (std::size_t(mask.rows - 1 - r) * std::size_t(image.width) + std::size_t(c)) *
                                std::size_t(image.channels);
      const std::size_t cell = std::size_t(r * mask.cols + c);
      mask.allowed[cell] = mask.allowed[cell] && image.samples[pixel] != 0;
    }
  }
  return mask;
}

/// The paper kept only the start/goal pairs where its robot could be spawned (Guzzi et al.
/// 2020, Sec. V-A: the green areas of Fig. 8). The rover's counterpart (experiment/spawn.hpp):
/// put down there, it settles within this many degrees of level. 20 degrees is the side slope
/// the rover still drives along (it does at 20-25, rolls at 40-50); a rover put down on the rim
/// of a hole leans further, into it.
inline constexpr int rover_spawn_max_tilt_degrees = 20;

/// The heading the rover starts a pair with: facing the goal.
inline double start_heading(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) {
  return std::atan2(goal.y() - start.y(), goal.x() - start.x());
}

/// `n` start/goal pairs at cell centres the mask allows, at least `min_distance` apart.
/// \throws lmp::Error if the mask allows no cell or no pair so far apart is found.
inline std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> random_pairs(const Heightmap& map, const Mask& mask,
                                                                             std::size_t n, double min_distance, Rng& rng) {
  if (mask.rows != map.rows() || mask.cols != map.cols()) throw Error("experiment: the mask is not of the map's size");
  std::vector<Eigen::Vector2d> cells;
  for (Eigen::Index r = 0; r < map.rows(); ++r) {
    for (Eigen::Index c = 0; c < map.cols(); ++c) {
      if (mask.at(r, c)) cells.push_back(cell_centre(map, r, c));
    }
  }
  if (cells.empty()) throw Error("experiment: the mask allows no start or goal");
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> pairs;
  for (std::size_t attempt = 0; pairs.size() < n; ++attempt) {
    if (attempt > 1000 * n + 1000) {
      throw Error("experiment: no start/goal pairs " + std::to_string(min_distance) + " m apart inside the mask");
    }
    const auto& a = cells[uniform_index(rng, cells.size())];
    const auto& b = cells[uniform_index(rng, cells.size())];
    if ((a - b).norm() >= min_distance) pairs.emplace_back(a, b);
  }
  return pairs;
}

}  // namespace lmp::experiment
