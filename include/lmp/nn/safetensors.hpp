// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <lmp/detail/file.hpp>
#include <lmp/error.hpp>

namespace lmp::nn {

/// One tensor of a safetensors file: its dtype ("F32", ...), shape and raw little-endian bytes.
struct SafeTensor {
  std::string dtype;
  std::vector<std::size_t> shape;
  std::vector<std::uint8_t> bytes;

  /// The values as floats. \throws lmp::Error unless the dtype is F32.
  [[nodiscard]] std::vector<float> floats(const std::string& name) const {
    if (dtype != "F32") throw Error(name + ": dtype " + dtype + ", expected F32");
    std::vector<float> v(bytes.size() / 4);
    for (std::size_t i = 0; i < v.size(); ++i) {
      std::uint32_t bits = std::uint32_t(bytes[4 * i]) | std::uint32_t(bytes[4 * i + 1]) << 8 |
                           std::uint32_t(bytes[4 * i + 2]) << 16 | std::uint32_t(bytes[4 * i + 3]) << 24;
      v[i] = std::bit_cast<float>(bits);
    }
    return v;
  }
  /// The values as doubles. \throws lmp::Error unless the dtype is F64.
  [[nodiscard]] std::vector<double> doubles(const std::string& name) const {
    if (dtype != "F64") throw Error(name + ": dtype " + dtype + ", expected F64");
    std::vector<double> v(bytes.size() / 8);
    for (std::size_t i = 0; i < v.size(); ++i) {
      std::uint64_t bits = 0;
      for (std::size_t b = 0; b < 8; ++b) bits |= std::uint64_t(bytes[8 * i + b]) << (8 * b);
      v[i] = std::bit_cast<double>(bits);
    }
    return v;
  }
};

/// The content of a safetensors file (https://github.com/huggingface/safetensors, format v0).
struct Safetensors {
  std::map<std::string, SafeTensor> tensors;
  std::map<std::string, std::string> metadata;
};

namespace detail {
inline std::size_t dtype_size(const std::string& dtype) {
  static const std::map<std::string, std::size_t> sizes = {
      {"BOOL", 1}, {"U8", 1}, {"I8", 1}, {"F8_E5M2", 1}, {"F8_E4M3", 1}, {"I16", 2}, {"U16", 2}, {"F16", 2},
      {"BF16", 2}, {"I32", 4}, {"U32", 4}, {"F32", 4}, {"F64", 8}, {"I64", 8}, {"U64", 8}};
  const auto it = sizes.find(dtype);
  return it == sizes.end() ? 0 : it->second;
}
}  // namespace detail

/// Parses a safetensors file's bytes strictly: the header must be valid JSON, every tensor must
/// have a known dtype, a shape and offsets that match its size, and the tensors must tile the
/// data section exactly. `name` labels error messages. \throws lmp::Error naming the problem.
inline Safetensors parse_safetensors(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.size() < 8) throw Error(name + ": truncated safetensors file (no header size)");
  std::uint64_t header_size = 0;
  for (int i = 7; i >= 0; --i) header_size = header_size << 8 | bytes[std::size_t(i)];
  if (header_size > bytes.size() - 8) throw Error(name + ": truncated safetensors file (header runs past the end)");
  if (header_size > (100u << 20)) throw Error(name + ": safetensors header larger than 100 MB");
  const std::span<const std::uint8_t> data = bytes.subspan(8 + header_size);
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(bytes.begin() + 8, bytes.begin() + 8 + std::ptrdiff_t(header_size));
  } catch (const nlohmann::json::exception& e) {
    throw Error(name + ": safetensors header is not valid JSON (" + e.what() + ")");
  }
  if (!header.is_object()) throw Error(name + ": safetensors header is not a JSON object");

  Safetensors file;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> extents;
  for (const auto& [key, value] : header.items()) {
    if (key == "__metadata__") {
      if (!value.is_object()) throw Error(name + ": __metadata__ is not an object");
      for (const auto& [k, v] : value.items()) {
        if (!v.is_string()) throw Error(name + ": metadata '" + k + "' is not a string");
        file.metadata[k] = v.get<std::string>();
      }
      continue;
    }
    const std::string where = name + ": tensor '" + key + "'";
    if (!value.is_object() || !value.contains("dtype") || !value.contains("shape") || !value.contains("data_offsets")) {
      throw Error(where + " needs dtype, shape and data_offsets");
    }
    const auto& dtype = value["dtype"];
    const auto& shape = value["shape"];
    const auto& offsets = value["data_offsets"];
    if (!dtype.is_string() || detail::dtype_size(dtype.get<std::string>()) == 0) {
      throw Error(where + " has an unknown dtype " + dtype.dump());
    }
    SafeTensor t;
    t.dtype = dtype.get<std::string>();
    if (!shape.is_array()) throw Error(where + ": shape is not an array");
    std::uint64_t count = 1;
    for (const auto& d : shape) {
      if (!d.is_number_unsigned()) throw Error(where + ": shape " + shape.dump() + " is not a list of sizes");
      const auto dim = d.get<std::uint64_t>();
      if (dim != 0 && count > std::numeric_limits<std::uint64_t>::max() / 8 / dim) throw Error(where + ": shape too large");
      count *= dim;
      t.shape.push_back(std::size_t(dim));
    }
    if (!offsets.is_array() || offsets.size() != 2 || !offsets[0].is_number_unsigned() ||
        !offsets[1].is_number_unsigned()) {
      throw Error(where + ": data_offsets must be [begin, end]");
    }
    const auto begin = offsets[0].get<std::uint64_t>(), end = offsets[1].get<std::uint64_t>();
    if (begin > end || end > data.size()) {
      throw Error(where + ": data_offsets [" + std::to_string(begin) + ", " + std::to_string(end) +
                  "] lie outside the " + std::to_string(data.size()) + " data bytes (truncated file?)");
    }
    if (end - begin != count * detail::dtype_size(t.dtype)) {
      throw Error(where + ": " + std::to_string(end - begin) + " bytes do not match shape " + shape.dump() +
                  " of " + t.dtype);
    }
    t.bytes.assign(data.begin() + std::ptrdiff_t(begin), data.begin() + std::ptrdiff_t(end));
    extents.emplace_back(begin, end);
    file.tensors.emplace(key, std::move(t));
  }
  std::sort(extents.begin(), extents.end());
  std::uint64_t covered = 0;
  for (const auto& [begin, end] : extents) {
    if (begin != covered) throw Error(name + ": tensors overlap or leave a hole in the data section");
    covered = end;
  }
  if (covered != data.size()) throw Error(name + ": " + std::to_string(data.size() - covered) + " bytes after the last tensor");
  return file;
}

inline Safetensors read_safetensors(const std::filesystem::path& path) {
  const auto bytes = lmp::detail::read_file(path);
  return parse_safetensors(bytes, path.string());
}

/// A tensor to write: name, shape and values, of float (F32) or double (F64).
template <class T>
struct TensorToWrite {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>, "safetensors writes F32 or F64");
  std::string name;
  std::vector<std::size_t> shape;
  std::span<const T> values;
};
using FloatTensor = TensorToWrite<float>;
using DoubleTensor = TensorToWrite<double>;

/// The bytes of a safetensors file holding the F32 tensors, then the F64 ones, in the given
/// order, and the metadata.
inline std::string encode_safetensors(std::span<const FloatTensor> tensors,
                                      const std::map<std::string, std::string>& metadata,
                                      std::span<const DoubleTensor> doubles = {}) {
  nlohmann::ordered_json header = nlohmann::ordered_json::object();
  if (!metadata.empty()) header["__metadata__"] = metadata;
  std::size_t offset = 0;
  const auto describe = [&](const auto& t, const char* dtype) {
    constexpr std::size_t size = sizeof(typename std::decay_t<decltype(t.values)>::value_type);
    std::size_t count = 1;
    for (std::size_t d : t.shape) count *= d;
    if (count != t.values.size()) throw Error("safetensors: tensor '" + t.name + "' values do not fill its shape");
    header[t.name] = {{"dtype", dtype}, {"shape", t.shape}, {"data_offsets", {offset, offset + size * count}}};
    offset += size * count;
  };
  for (const auto& t : tensors) describe(t, "F32");
  for (const auto& t : doubles) describe(t, "F64");
  std::string text = header.dump();
  text.append((8 - text.size() % 8) % 8, ' ');  // align the data to 8 bytes
  std::string out(8, '\0');
  for (int i = 0; i < 8; ++i) out[std::size_t(i)] = char((std::uint64_t(text.size()) >> (8 * i)) & 0xff);
  out += text;
  const auto append = [&](const auto& t) {
    for (const auto v : t.values) {
      const auto bits = std::bit_cast<std::conditional_t<sizeof(v) == 4, std::uint32_t, std::uint64_t>>(v);
      for (std::size_t i = 0; i < sizeof(v); ++i) out += char((bits >> (8 * i)) & 0xff);
    }
  };
  for (const auto& t : tensors) append(t);
  for (const auto& t : doubles) append(t);
  return out;
}

}  // namespace lmp::nn
