// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// libFuzzer harness: any bytes given to the training-checkpoint reader either parse or raise
// lmp::Error, and what parses encodes and parses back to the same checkpoint.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <lmp/data/training_checkpoint.hpp>
#include <lmp/error.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const lmp::data::TrainingCheckpoint c = lmp::data::parse_checkpoint({data, size}, "fuzz.checkpoint");
    const std::string bytes = lmp::data::encode_checkpoint(c);
    const auto back = lmp::data::parse_checkpoint({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "again");
    if (lmp::data::encode_checkpoint(back) != bytes) std::abort();  // what parses writes back the same
  } catch (const lmp::Error&) {
  }
  return 0;
}
