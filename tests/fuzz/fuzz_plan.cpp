// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors

// libFuzzer harness: any bytes given to the plan reader either parse or raise lmp::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <lmp/error.hpp>
#include <lmp/planner/plan_json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const lmp::PlanFile plan = lmp::parse_plan_json({reinterpret_cast<const char*>(data), size}, "fuzz.json");
    if (!plan.edges.empty() && plan.states.size() != plan.edges.size() + 1) __builtin_trap();
  } catch (const lmp::Error&) {
  }
  return 0;
}
