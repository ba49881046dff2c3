// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>

#include <lmp/detail/file.hpp>
#include <lmp/detail/json.hpp>
#include <lmp/error.hpp>
#include <lmp/model/geometric_model.hpp>

namespace lmp {

/// The geometric baseline's parameters from the JSON that lmp baseline writes: a positive
/// "footprint_radius" and the arrays "success" (6 numbers) and "duration" (3), all finite.
/// \throws lmp::Error naming the file and the field.
inline GeometricParameters parse_geometric_parameters(std::string_view text, const std::string& name) {
  const nlohmann::json j = detail::parse_json(text, name);
  if (!j.is_object()) throw Error(name + ": expected an object");
  GeometricParameters p;
  const auto radius = j.find("footprint_radius");
  if (radius == j.end() || !radius->is_number() || !std::isfinite(radius->get<double>()) || !(radius->get<double>() > 0)) {
    throw Error(name + ": \"footprint_radius\" must be a positive number of metres");
  }
  p.footprint_radius = radius->get<double>();
  const auto numbers = [&](const char* key, auto& out) {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_array() || it->size() != out.size()) {
      throw Error(name + ": \"" + key + "\" must be an array of " + std::to_string(out.size()) + " numbers");
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!(*it)[i].is_number() || !std::isfinite((*it)[i].template get<double>())) {
        throw Error(name + ": \"" + key + "\" holds something that is not a finite number");
      }
      out[i] = (*it)[i].template get<double>();
    }
  };
  numbers("success", p.success);
  numbers("duration", p.duration);
  return p;
}

inline GeometricParameters read_geometric_parameters(const std::filesystem::path& path) {
  const auto bytes = detail::read_file(path);
  return parse_geometric_parameters({reinterpret_cast<const char*>(bytes.data()), bytes.size()}, path.string());
}

}  // namespace lmp
