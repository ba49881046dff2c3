// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include <lmp/error.hpp>

namespace lmp::detail {

/// Parses JSON text. \throws lmp::Error naming `name` and nlohmann's position and reason.
inline nlohmann::json parse_json(std::string_view text, const std::string& name) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(name + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace lmp::detail
