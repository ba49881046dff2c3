// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// Evaluating a network allocates nothing once its Workspace exists: operator new is counted,
// and Eigen's own allocations are forbidden (EIGEN_RUNTIME_NO_MALLOC, assertions on). Its own
// executable, so that these settings touch no other test.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include <lmp/nn/architectures.hpp>

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

template <class Net>
int check(const char* name) {
  Net net;
  lmp::Rng rng(1);
  for (auto& p : net.parameters()) p = float(lmp::uniform(rng, -0.2, 0.2));
  std::vector<float> patch(Net::patch_values, 0.1f);
  std::vector<typename Net::Motion> motions(40, typename Net::Motion(0.1f, 0.2f));
  std::vector<lmp::nn::Estimate<float>> out(40);
  typename Net::Workspace ws;
  net.evaluate(patch.data(), motions[0], ws);  // warm up
  const long before = allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  float sum = 0;
  for (int k = 0; k < 3; ++k) {
    const auto f = net.features(patch.data(), ws);
    sum += net.head(f, motions[0]).success;
    net.head(f, motions, out);
    sum += net.evaluate(patch.data(), motions[1], ws).regression + out[39].success;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const long count = allocations.load() - before;
  std::printf("%s: %ld allocations in 3 x (features, head, batched head, evaluate) (checksum %g)\n", name, count,
              double(sum));
  return count == 0 ? 0 : 1;
}

int main() {
  const int failed = check<lmp::nn::DiffDriveNet<float>>("DiffDriveNet") + check<lmp::nn::RoverNet<float>>("RoverNet");
  std::printf("%d passed, %d failed\n", 2 - failed, failed);
  return failed;
}
