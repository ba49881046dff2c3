// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// libFuzzer harness: any bytes given to the dataset manifest reader either parse or raise
// lmp::Error. (Chunk files are NPY files: the npy harness covers their reader.)
#include <cstddef>
#include <cstdint>

#include <lmp/data/dataset.hpp>
#include <lmp/error.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto m = lmp::data::parse_manifest({reinterpret_cast<const char*>(data), size}, "fuzz.json");
    (void)m.chunks();
    if (!m.terrains.empty()) (void)m.chunk_terrain(m.chunks());
  } catch (const lmp::Error&) {
  }
  return 0;
}
