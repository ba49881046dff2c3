// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// libFuzzer harness: any bytes given to the weight reader either load or raise lmp::Error.
#include <cstddef>
#include <cstdint>

#include <lmp/error.hpp>
#include <lmp/nn/architectures.hpp>
#include <lmp/nn/weights.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const lmp::nn::Safetensors file = lmp::nn::parse_safetensors({data, size}, "fuzz.safetensors");
    for (const auto& [name, tensor] : file.tensors) {
      if (tensor.dtype == "F32") (void)tensor.floats(name);
    }
    lmp::nn::DiffDriveNet<float> net;
    lmp::nn::load_weights(net, file, "fuzz.safetensors");
  } catch (const lmp::Error&) {
  }
  return 0;
}
