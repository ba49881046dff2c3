// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// The one place the version is written; CMakeLists.txt reads it from here.
#define LMP_VERSION_MAJOR 0
#define LMP_VERSION_MINOR 1
#define LMP_VERSION_PATCH 0

namespace lmp {
/// The library's version as "major.minor.patch".
inline constexpr const char* version_string = "0.1.0";
}  // namespace lmp
