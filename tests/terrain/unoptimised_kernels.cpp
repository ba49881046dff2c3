// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
// Compiled by CTest at -O0 with warnings as errors: unoptimised, GCC defines some intrinsics
// (the AVX-512 *_round ones) as macros that check their arguments otherwise, so a Debug build
// of a user's project must compile lmp's vector kernels too.
#include <lmp/nn/bf16_net.hpp>
#include <lmp/nn/conv2d_bf16.hpp>
#include <lmp/terrain/patch.hpp>

int main() { return 0; }
