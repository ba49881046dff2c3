// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// libFuzzer harness: any bytes given to the PNG reader either decode or raise lmp::Error.
#include <cstddef>
#include <cstdint>

#include <lmp/error.hpp>
#include <lmp/io/png.hpp>
#include <lmp/terrain/heightmap_io.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const lmp::Image image = lmp::decode_png({data, size}, "fuzz.png");
    (void)lmp::heightmap_from_image(image, {.resolution = 0.02, .height_scale = 0.5}, "fuzz.png");
  } catch (const lmp::Error&) {
  }
  return 0;
}
