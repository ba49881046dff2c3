// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// The kd-tree index against the brute-force oracle, on random data in both spaces.
#include <doctest/doctest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <lmp/nearest/concepts.hpp>
#include <lmp/nearest/kd_tree.hpp>
#include <lmp/nearest/linear.hpp>
#include <lmp/space/r2.hpp>
#include <lmp/space/se2.hpp>

static_assert(lmp::NearestIndex<lmp::KdTreeIndex<lmp::R2Space<double>>, lmp::R2Space<double>>);
static_assert(lmp::NearestIndex<lmp::LinearIndex<lmp::Se2Space<double>>, lmp::Se2Space<double>>);

namespace {
template <class Space>
Space make_space();
template <>
lmp::R2Space<double> make_space() {
  return lmp::R2Space<double>(lmp::Box<double, 2>({0, 0}, {10, 5}));
}
template <>
lmp::Se2Space<double> make_space() {
  return lmp::Se2Space<double>(lmp::Box<double, 2>({0, 0}, {10, 5}), 0.3);
}
}  // namespace

TEST_CASE_TEMPLATE("kd-tree index agrees with brute force on nearest and radius queries", Space, lmp::R2Space<double>,
                   lmp::Se2Space<double>) {
  const Space space = make_space<Space>();
  lmp::KdTreeIndex<Space> tree(space);
  lmp::LinearIndex<Space> linear(space);
  lmp::Rng rng(21);
  std::vector<std::size_t> a, b;
  for (int n = 0; n < 1500; ++n) {
    const auto s = space.sample(rng);
    CHECK(tree.add(s) == linear.add(s));
    if (n % 100 != 0) continue;
    CAPTURE(n);
    for (int k = 0; k < 50; ++k) {
      const auto q = space.sample(rng);
      CHECK(tree.nearest(q) == linear.nearest(q));
      const double radius = lmp::uniform(rng, 0.0, 1.5);
      tree.within(q, radius, a);
      linear.within(q, radius, b);
      CHECK(a == b);
    }
    // Querying a stored state finds itself at distance 0 (or an earlier duplicate).
    CHECK(space.distance(s, tree.state(tree.nearest(s))) == 0.0);
  }
  CHECK(tree.size() == 1500);
}

TEST_CASE_TEMPLATE("removed states leave every later query; the rest still agree with a plain scan", Space,
                   lmp::R2Space<double>, lmp::Se2Space<double>) {
  static_assert(lmp::RemovableNearestIndex<lmp::KdTreeIndex<Space>, Space>);
  static_assert(lmp::RemovableNearestIndex<lmp::LinearIndex<Space>, Space>);
  const Space space = make_space<Space>();
  lmp::KdTreeIndex<Space> tree(space);
  lmp::LinearIndex<Space> linear(space);
  std::vector<typename Space::State> states;
  std::vector<bool> alive;
  lmp::Rng rng(5);
  std::vector<std::size_t> a, b, expected;
  for (int n = 0; n < 1200; ++n) {
    states.push_back(space.sample(rng));
    alive.push_back(true);
    tree.add(states.back());
    linear.add(states.back());
    if (lmp::uniform01(rng) < 0.4) {  // remove a random state, perhaps one already removed
      const std::size_t i = lmp::uniform_index(rng, states.size());
      tree.remove(i);
      linear.remove(i);
      alive[i] = false;
    }
    if (n % 150 != 0) continue;
    const auto q = space.sample(rng);
    const double radius = lmp::uniform(rng, 0.2, 2.0);
    expected.clear();
    std::size_t nearest = states.size();
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (!alive[i]) continue;
      if (space.distance(q, states[i]) <= radius) expected.push_back(i);
      if (nearest == states.size() || space.distance(q, states[i]) < space.distance(q, states[nearest])) nearest = i;
    }
    CAPTURE(n);
    if (nearest == states.size()) {  // every state so far removed
      CHECK_THROWS_AS((void)tree.nearest(q), lmp::Error);
      continue;
    }
    CHECK(tree.nearest(q) == nearest);
    CHECK(linear.nearest(q) == nearest);
    tree.within(q, radius, a);
    linear.within(q, radius, b);
    CHECK(a == expected);
    CHECK(b == expected);
    CHECK(tree.live() == std::size_t(std::count(alive.begin(), alive.end(), true)));
  }
  // With every state removed, nearest() reports an empty index instead of a stale number.
  for (std::size_t i = 0; i < states.size(); ++i) tree.remove(i);
  CHECK(tree.live() == 0);
  CHECK_THROWS_AS((void)tree.nearest(states.front()), lmp::Error);
}
