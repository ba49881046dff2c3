// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// lmp stays header-only by compiling stb's PNG decoder and zlib compressor into each translation
// unit that needs them, as static functions (STB_*_STATIC). A unit that also compiles its own stb
// implementation must do so without including these stb headers twice.
#if defined(STBI_INCLUDE_STB_IMAGE_H) && !defined(LMP_DETAIL_STB_IMAGE)
#error "lmp: include lmp's headers before <stb_image.h>; lmp compiles its own static copy of stb"
#endif
#define LMP_DETAIL_STB_IMAGE

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_NO_STDIO                    // lmp reads the bytes itself, with its own errors
#define STBI_NO_LINEAR
#define STBI_NO_HDR
#define STBI_MAX_DIMENSIONS (1 << 15)    // 32768 px a side: larger is not a heightmap but an attack
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
