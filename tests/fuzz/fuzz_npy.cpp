// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// libFuzzer harness: any bytes given to the .npy reader either parse or raise lmp::Error.
#include <cstddef>
#include <cstdint>

#include <lmp/error.hpp>
#include <lmp/io/npy.hpp>
#include <lmp/terrain/heightmap_io.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const lmp::NpyArray array = lmp::parse_npy({data, size}, "fuzz.npy");
    (void)lmp::heightmap_from_npy(array, {.resolution = 0.02}, "fuzz.npy");
  } catch (const lmp::Error&) {
  }
  return 0;
}
