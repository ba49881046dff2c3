// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// nanoflann 1.4 copies a tree's bounding box before computing it; GCC sees that once inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <nanoflann.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/space/concepts.hpp>

namespace lmp {

/// Nearest-neighbour index on a nanoflann dynamic kd-tree (nanoflann 1.4) over the space's
/// embedding. Queries are exact under the space's own distance: since the embedding never
/// overestimates it, a radius query on embeddings returns a superset that is then filtered, and
/// the nearest state is found by a radius query around the embedding's nearest candidate.
template <EmbeddedSpace S>
class KdTreeIndex {
 public:
  using State = typename S::State;
  using Scalar = typename S::Scalar;
  static constexpr int k = S::embedding_dimension;

  explicit KdTreeIndex(S space) : space_(std::move(space)), points_{}, tree_(make_tree(points_)) {}
  KdTreeIndex(const KdTreeIndex&) = delete;  // the tree points into points_
  KdTreeIndex& operator=(const KdTreeIndex&) = delete;

  std::size_t add(const State& s) {
    states_.push_back(s);
    removed_.push_back(false);
    points_.coordinates.push_back(embed(s));
    const auto index = static_cast<std::uint32_t>(states_.size() - 1);
    tree_->addPoints(index, index);
    return states_.size() - 1;
  }
  /// Takes state i out of all later queries (its number is not reused).
  void remove(std::size_t i) {
    if (i < states_.size() && !removed_[i]) {
      removed_[i] = true;
      ++removed_count_;
      tree_->removePoint(i);
    }
  }
  /// How many states were added, removed ones included (the numbers in use).
  [[nodiscard]] std::size_t size() const { return states_.size(); }
  /// How many states the queries see.
  [[nodiscard]] std::size_t live() const { return states_.size() - removed_count_; }
  [[nodiscard]] const State& state(std::size_t i) const { return states_[i]; }

  /// The nearest state's number (the smallest among equals, unless the embedding is isometric:
  /// then the kd-tree's pick among exact ties). \throws std::logic_error if empty.
  [[nodiscard]] std::size_t nearest(const State& q) const {
    if (live() == 0) throw Error("KdTreeIndex::nearest: the index is empty");
    const auto e = embed(q);
    std::uint32_t candidate = 0;
    Scalar squared = 0;
    nanoflann::KNNResultSet<Scalar, std::uint32_t> result(1);
    result.init(&candidate, &squared);
    tree_->findNeighbors(result, e.data(), nanoflann::SearchParams());
    if constexpr (isometric_embedding<S>()) return candidate;  // ties: the kd-tree's choice
    const Scalar bound = space_.distance(q, states_[candidate]);
    std::size_t best = candidate;
    Scalar best_distance = bound;
    for (const auto& [i, d2] : radius_query(e, bound)) {
      (void)d2;
      const Scalar d = space_.distance(q, states_[i]);
      if (d < best_distance || (d == best_distance && i < best)) best = i, best_distance = d;
    }
    return best;
  }

  /// The numbers of the states at distance <= radius, in increasing order.
  void within(const State& q, Scalar radius, std::vector<std::size_t>& out) const {
    out.clear();
    if (live() == 0 || !(radius >= 0)) return;
    for (const auto& [i, d2] : radius_query(embed(q), radius)) {
      (void)d2;
      if (space_.distance(q, states_[i]) <= radius) out.push_back(i);
    }
    std::sort(out.begin(), out.end());
  }

 private:
  struct Points {
    std::vector<std::array<Scalar, k>> coordinates;
    [[nodiscard]] std::size_t kdtree_get_point_count() const { return coordinates.size(); }
    [[nodiscard]] Scalar kdtree_get_pt(std::size_t i, std::size_t d) const { return coordinates[i][d]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<Scalar, Points>, Points, k,
                                                          std::uint32_t>;

  static std::unique_ptr<Tree> make_tree(const Points& points) {
    return std::make_unique<Tree>(k, points, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  }

  [[nodiscard]] std::array<Scalar, k> embed(const State& q) const {
    const auto e = space_.embed(q);
    std::array<Scalar, k> p;
    for (int i = 0; i < k; ++i) p[std::size_t(i)] = e[i];
    return p;
  }

  // Every point whose embedding lies within `radius` (plus a rounding margin) of e.
  [[nodiscard]] std::vector<std::pair<std::uint32_t, Scalar>> radius_query(const std::array<Scalar, k>& e,
                                                                           Scalar radius) const {
    std::vector<std::pair<std::uint32_t, Scalar>> matches;
    const Scalar r = radius * (1 + 8 * std::numeric_limits<Scalar>::epsilon()) + std::numeric_limits<Scalar>::min();
    nanoflann::RadiusResultSet<Scalar, std::uint32_t> result(r * r, matches);
    tree_->findNeighbors(result, e.data(), nanoflann::SearchParams(32, 0, false));
    return matches;
  }

  S space_;
  std::vector<State> states_;
  std::vector<bool> removed_;
  std::size_t removed_count_ = 0;
  Points points_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace lmp
