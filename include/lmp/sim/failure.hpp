// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <array>

namespace lmp::sim {

/// Why a simulated motion failed. `contact` is the differential drive's collision; the rest the
/// rover's. Datasets store it by number (data::MotionRecord).
enum class Failure : int { none = 0, contact = 1, stuck = 2, flipped = 3, timeout = 4, off_map = 5 };
inline constexpr std::array<const char*, 6> failure_names{"none", "contact", "stuck", "flipped", "timeout", "off_map"};

}  // namespace lmp::sim
