// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <lmp/detail/file.hpp>
#include <lmp/error.hpp>
#include <lmp/nn/local_motion_net.hpp>
#include <lmp/nn/safetensors.hpp>

namespace lmp::nn {

/// A tensor shape as text, "[2, 3]", for messages.
inline std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

/// The architecture a weight file declares in its metadata ("" if none).
inline std::string architecture_of(const Safetensors& file) {
  const auto it = file.metadata.find("architecture");
  return it == file.metadata.end() ? std::string() : it->second;
}

/// The motion scale a weight file declares ("motion_scale": comma-separated factors, one per
/// motion input; see LocalMotionNet::motion_scale), or ones (the published convention) if none.
/// \throws lmp::Error if it is malformed.
template <class Arch, class T>
typename LocalMotionNet<Arch, T>::Motion motion_scale_of(const Safetensors& file, const std::string& name) {
  using Motion = typename LocalMotionNet<Arch, T>::Motion;
  const auto it = file.metadata.find("motion_scale");
  if (it == file.metadata.end()) return Motion::Ones();
  Motion scale;
  const std::string& text = it->second;
  std::size_t begin = 0;
  for (int k = 0; k < Arch::motion_size; ++k) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    double v = 0;
    const auto [ptr, ec] = std::from_chars(text.data() + begin, text.data() + end, v);
    const bool representable = std::isfinite(v) && std::abs(v) <= double(std::numeric_limits<T>::max()) && T(v) != T(0);
    if (ec != std::errc() || ptr != text.data() + end || !representable || (k + 1 < Arch::motion_size) != (end < text.size())) {
      throw Error(name + ": metadata motion_scale '" + text + "' must be " + std::to_string(Arch::motion_size) +
                  " finite, non-zero factors separated by commas");
    }
    scale[k] = T(v);
    begin = end + 1;
  }
  return scale;
}

/// The motion scale as metadata text: shortest round-trip decimals.
template <class Motion>
std::string motion_scale_text(const Motion& scale) {
  std::string text;
  for (Eigen::Index k = 0; k < scale.size(); ++k) {
    char b[32];
    const auto [end, ec] = std::to_chars(b, b + sizeof b, scale[k]);
    if (k) text += ',';
    text.append(b, end);
  }
  return text;
}

/// Sets the network's parameters and motion scale from a parsed weight file; the network is
/// unchanged on error.
/// \throws lmp::Error naming the tensor: missing, unexpected, another dtype, a wrong shape, a
/// non-finite value; or a wrong architecture name or motion scale.
template <class Arch, class T>
void load_weights(LocalMotionNet<Arch, T>& net, const Safetensors& file, const std::string& name) {
  const std::string architecture = architecture_of(file);
  if (architecture != Arch::name) {
    throw Error(name + ": architecture '" + architecture + "' in the metadata, expected '" + std::string(Arch::name) + "'");
  }
  std::vector<std::string> names;
  const auto specs = LocalMotionNet<Arch, T>::tensors_with_names(names);
  std::vector<T> parameters(net.parameters().begin(), net.parameters().end());
  std::set<std::string> expected(names.begin(), names.end());
  for (const auto& [key, tensor] : file.tensors) {
    if (!expected.count(key)) throw Error(name + ": unexpected tensor '" + key + "' for " + std::string(Arch::name));
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto it = file.tensors.find(names[i]);
    if (it == file.tensors.end()) throw Error(name + ": missing tensor '" + names[i] + "'");
    const std::string where = name + ": tensor '" + names[i] + "'";
    if (it->second.shape != specs[i].shape) {
      throw Error(where + " has shape " + shape_text(it->second.shape) + ", expected " +
                  shape_text(specs[i].shape));
    }
    const std::vector<float> values = it->second.floats(where);
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (!std::isfinite(values[k])) throw Error(where + " holds a non-finite value at index " + std::to_string(k));
      parameters[specs[i].offset + k] = T(values[k]);
    }
  }
  const auto scale = motion_scale_of<Arch, T>(file, name);
  std::copy(parameters.begin(), parameters.end(), net.parameters().begin());
  net.set_motion_scale(scale);
}

/// Loads a network's weights from a .safetensors file.
template <class Arch, class T>
void load_weights(LocalMotionNet<Arch, T>& net, const std::filesystem::path& path) {
  load_weights(net, read_safetensors(path), path.string());
}

/// The bytes of the network's weight file: PyTorch names and layouts, metadata with the
/// architecture, the motion scale and any extra entries.
template <class Arch, class T>
std::string encode_weights(const LocalMotionNet<Arch, T>& net, std::map<std::string, std::string> metadata = {}) {
  std::vector<std::string> names;
  const auto specs = LocalMotionNet<Arch, T>::tensors_with_names(names);
  std::vector<float> values(net.parameters().begin(), net.parameters().end());
  std::vector<FloatTensor> tensors;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::size_t count = 1;
    for (std::size_t d : specs[i].shape) count *= d;
    tensors.push_back({names[i], specs[i].shape, std::span<const float>(values).subspan(specs[i].offset, count)});
  }
  metadata["architecture"] = std::string(Arch::name);
  metadata["motion_scale"] = motion_scale_text(net.motion_scale());
  return encode_safetensors(tensors, metadata);
}

/// Writes the network's weights to a .safetensors file, atomically.
template <class Arch, class T>
void save_weights(const LocalMotionNet<Arch, T>& net, const std::filesystem::path& path,
                  std::map<std::string, std::string> metadata = {}) {
  lmp::detail::write_file_atomically(path, encode_weights(net, std::move(metadata)));
}

}  // namespace lmp::nn
