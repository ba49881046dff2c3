// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// libFuzzer harness: any bytes given to the experiment's pair reader either parse or raise
// lmp::Error, and what parses analyses and writes back without error.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include <lmp/error.hpp>
#include <lmp/experiment/pair_result.hpp>
#include <lmp/sim/failure.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto r = lmp::experiment::parse_pair_result({reinterpret_cast<const char*>(data), size}, lmp::sim::failure_names, "fuzz.json");
    std::vector<lmp::experiment::PathTrial> trials;
    for (const auto& [name, t] : r.trials) trials.push_back(t);
    const auto report = lmp::experiment::analyse(trials);  // accepted pairs must analyse
    (void)lmp::experiment::pair_result_json(r, lmp::sim::failure_names);
    if (report.solved > trials.size()) __builtin_trap();
  } catch (const lmp::Error&) {
  }
  return 0;
}
