// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// libFuzzer harness: any bytes given to the geometric baseline's parameter reader either parse
// into finite parameters with a positive footprint or raise lmp::Error.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <lmp/error.hpp>
#include <lmp/model/geometric_json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto p = lmp::parse_geometric_parameters({reinterpret_cast<const char*>(data), size}, "fuzz.json");
    if (!(p.footprint_radius > 0)) __builtin_trap();
    for (const double w : p.success) {
      if (!std::isfinite(w)) __builtin_trap();
    }
  } catch (const lmp::Error&) {
  }
  return 0;
}
