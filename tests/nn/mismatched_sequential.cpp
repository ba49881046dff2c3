// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
// Must not compile: a 10-value layer feeds a layer that expects 12 values.
#include <lmp/nn/linear.hpp>
#include <lmp/nn/sequential.hpp>

using Broken = lmp::nn::Sequential<lmp::nn::Linear<4, 10>, lmp::nn::Linear<12, 2>>;
int main() { return int(Broken::parameter_count); }
