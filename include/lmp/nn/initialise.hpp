// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <lmp/random.hpp>

namespace lmp::nn {

/// He-style uniform initialisation of a LocalMotionNet, tensor by tensor: weights uniform in
/// +-sqrt(6 / fan_in) (fan_in = the product of all but the first dimension), biases 0. The
/// starting point of training, and a deterministic stand-in for trained weights.
template <class Net>
void initialise(Net& net, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::string> names;
  for (const auto& spec : Net::tensors_with_names(names)) {
    std::size_t count = 1, fan_in = 1;
    for (std::size_t d = 0; d < spec.shape.size(); ++d) {
      count *= spec.shape[d];
      if (d > 0) fan_in *= spec.shape[d];
    }
    const double bound = spec.suffix == "weight" ? std::sqrt(6.0 / double(fan_in)) : 0.0;
    for (std::size_t k = 0; k < count; ++k) {
      net.parameters()[spec.offset + k] = typename Net::Scalar(uniform(rng, -bound, bound));
    }
  }
}

}  // namespace lmp::nn
