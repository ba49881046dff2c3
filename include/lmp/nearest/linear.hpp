// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/space/concepts.hpp>

namespace lmp {

/// Brute-force nearest-neighbour index: every query scans every state. The test oracle of the
/// kd-tree, and fast enough for small trees.
template <ConfigurationSpace S>
class LinearIndex {
 public:
  using State = typename S::State;
  using Scalar = typename S::Scalar;

  explicit LinearIndex(S space) : space_(std::move(space)) {}

  std::size_t add(const State& s) {
    states_.push_back(s);
    removed_.push_back(false);
    return states_.size() - 1;
  }
  /// Takes state i out of all later queries (its number is not reused).
  void remove(std::size_t i) {
    if (i < states_.size() && !removed_[i]) removed_[i] = true, ++removed_count_;
  }
  /// How many states were added, removed ones included (the numbers in use).
  [[nodiscard]] std::size_t size() const { return states_.size(); }
  /// How many states the queries see.
  [[nodiscard]] std::size_t live() const { return states_.size() - removed_count_; }
  [[nodiscard]] const State& state(std::size_t i) const { return states_[i]; }

  /// The nearest state's number. \throws std::logic_error on an empty index.
  [[nodiscard]] std::size_t nearest(const State& q) const {
    if (live() == 0) throw Error("LinearIndex::nearest: the index is empty");
    std::size_t best = 0;
    Scalar best_distance = std::numeric_limits<Scalar>::infinity();
    for (std::size_t i = 0; i < states_.size(); ++i) {
      if (removed_[i]) continue;
      const Scalar d = space_.distance(q, states_[i]);
      if (d < best_distance) best = i, best_distance = d;
    }
    return best;
  }

  /// The numbers of the states at distance <= radius, in increasing order.
  void within(const State& q, Scalar radius, std::vector<std::size_t>& out) const {
    out.clear();
    for (std::size_t i = 0; i < states_.size(); ++i) {
      if (!removed_[i] && space_.distance(q, states_[i]) <= radius) out.push_back(i);
    }
  }

 private:
  S space_;
  std::vector<State> states_;
  std::vector<bool> removed_;
  std::size_t removed_count_ = 0;
};

}  // namespace lmp
