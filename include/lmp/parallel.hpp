// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace lmp {

/// The seed of the k-th of many independent random streams drawn from one seed (the k-th run of
/// a plan, the k-th start of an experiment): `seed` mixed with k times the 64-bit golden ratio,
/// so that neighbouring k give unrelated mt19937_64 streams.
[[nodiscard]] constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t k) {
  return seed ^ (0x9e3779b97f4a7c15ull * (k + 1));
}

/// Runs job(i, state) for every i in [0, n) on up to `threads` threads (the calling thread one
/// of them), each thread taking the next i and holding its own state from make_state() (a
/// simulator, scratch buffers). After each job, on_done(i) runs under a lock (progress bars).
/// Which thread runs which i varies, so jobs must write only their own outputs. The first
/// exception stops the remaining jobs and is rethrown here.
template <class MakeState, class Job, class OnDone>
void parallel_for(std::size_t n, int threads, MakeState make_state, Job job, OnDone on_done) {
  std::atomic<std::size_t> next{0};
  std::mutex lock;
  std::exception_ptr failure;
  const auto worker = [&] {
    try {
      auto state = make_state();
      for (std::size_t i; (i = next++) < n;) {
        job(i, state);
        const std::lock_guard guard(lock);
        on_done(i);
      }
    } catch (...) {
      const std::lock_guard guard(lock);
      if (!failure) failure = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  const std::size_t helpers = std::min<std::size_t>(std::max(threads, 1), std::max<std::size_t>(n, 1)) - 1;
  for (std::size_t k = 0; k < helpers; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

/// Runs job(i) for every i in [0, n) on up to `threads` threads.
template <class Job>
void parallel_for(std::size_t n, int threads, Job job) {
  parallel_for(n, threads, [] { return 0; }, [&](std::size_t i, int) { job(i); }, [](std::size_t) {});
}

}  // namespace lmp
