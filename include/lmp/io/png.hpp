// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <lmp/detail/file.hpp>
#include <lmp/detail/stb.hpp>
#include <lmp/error.hpp>

namespace lmp {

/// A decoded image: samples row-major with the top row first, `channels` per pixel, each in
/// [0, 2^bit_depth - 1].
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;   ///< 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  int bit_depth = 8;  ///< 8 or 16
  std::vector<std::uint16_t> samples;
};

namespace detail {

inline std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::uint8_t b : bytes) crc = table[(crc ^ b) & 0xff] ^ (crc >> 8);
  return ~crc;
}

/// The PNG's bytes after checking every chunk's bounds and CRC (stb checks neither), without
/// empty IDAT chunks (legal, but they make stb pass a null pointer to memcpy).
/// \throws lmp::Error naming the first bad chunk.
inline std::vector<std::uint8_t> checked_png_chunks(std::span<const std::uint8_t> bytes, const std::string& name) {
  std::vector<std::uint8_t> out(bytes.begin(), bytes.begin() + 8);
  std::size_t at = 8;
  while (true) {
    if (bytes.size() - at < 12) throw Error(name + ": corrupt PNG (truncated before IEND)");
    const std::uint32_t length = std::uint32_t(bytes[at]) << 24 | std::uint32_t(bytes[at + 1]) << 16 |
                                 std::uint32_t(bytes[at + 2]) << 8 | std::uint32_t(bytes[at + 3]);
    const std::string type(reinterpret_cast<const char*>(bytes.data() + at + 4), 4);
    if (length > bytes.size() - at - 12) throw Error(name + ": corrupt PNG (chunk '" + type + "' runs past the end)");
    const std::size_t crc_at = at + 8 + length;
#ifndef LMP_FUZZING  // fuzzers skip the check, so that their mutations reach the decoder
    const std::uint32_t stored = std::uint32_t(bytes[crc_at]) << 24 | std::uint32_t(bytes[crc_at + 1]) << 16 |
                                 std::uint32_t(bytes[crc_at + 2]) << 8 | std::uint32_t(bytes[crc_at + 3]);
    if (crc32(bytes.subspan(at + 4, length + 4)) != stored) {
      throw Error(name + ": corrupt PNG (chunk '" + type + "' fails its CRC check)");
    }
#endif
    if (!(type == "IDAT" && length == 0)) out.insert(out.end(), bytes.begin() + std::ptrdiff_t(at), bytes.begin() + std::ptrdiff_t(crc_at + 4));
    at = crc_at + 4;
    if (type == "IEND") return out;
  }
}

}  // namespace detail

/// Decodes PNG bytes (any PNG colour type; palettes become RGB, bit depths below 8 become 8).
/// `name` labels error messages. \throws lmp::Error naming the problem.
inline Image decode_png(std::span<const std::uint8_t> bytes, const std::string& name) {
  static constexpr std::uint8_t signature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < sizeof signature ||
      !std::equal(std::begin(signature), std::end(signature), bytes.begin())) {
    throw Error(name + ": not a PNG file (bad signature)");
  }
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) throw Error(name + ": file too large");
  const std::vector<std::uint8_t> checked = detail::checked_png_chunks(bytes, name);
  const auto length = static_cast<int>(checked.size());
  Image image;
  if (!stbi_info_from_memory(checked.data(), length, &image.width, &image.height, &image.channels)) {
    throw Error(name + ": corrupt PNG (" + stbi_failure_reason() + ")");
  }
  image.bit_depth = stbi_is_16_bit_from_memory(checked.data(), length) ? 16 : 8;
  int w = 0, h = 0, c = 0;
  const auto count = [&] { return std::size_t(w) * std::size_t(h) * std::size_t(c); };
  if (image.bit_depth == 16) {
    std::unique_ptr<stbi_us, void (*)(void*)> data(
        stbi_load_16_from_memory(checked.data(), length, &w, &h, &c, 0), stbi_image_free);
    if (!data) throw Error(name + ": corrupt PNG (" + stbi_failure_reason() + ")");
    image.samples.assign(data.get(), data.get() + count());
  } else {
    std::unique_ptr<stbi_uc, void (*)(void*)> data(
        stbi_load_from_memory(checked.data(), length, &w, &h, &c, 0), stbi_image_free);
    if (!data) throw Error(name + ": corrupt PNG (" + stbi_failure_reason() + ")");
    image.samples.assign(data.get(), data.get() + count());
  }
  if (w != image.width || h != image.height || c != image.channels) {
    throw Error(name + ": corrupt PNG (header and data disagree)");
  }
  return image;
}

/// Reads and decodes a PNG file; see decode_png.
inline Image read_png(const std::filesystem::path& path) {
  const auto bytes = detail::read_file(path);
  return decode_png(bytes, path.string());
}

namespace detail {

inline void append_be32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((v >> shift) & 0xff);
}

inline void append_png_chunk(std::string& out, const char (&type)[5], std::string_view data) {
  append_be32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out.size();
  out.append(type, 4);
  out.append(data);
  const auto* typed = reinterpret_cast<const std::uint8_t*>(out.data() + start);
  append_be32(out, crc32({typed, data.size() + 4}));
}

}  // namespace detail

/// Encodes an image with 1 (grey) or 3 (RGB) channels at 8 or 16 bits as PNG bytes.
/// (stb's own writer has no 16-bit output, so the chunks are written here.)
/// \throws lmp::Error for another channel count or depth, or a sample count that does not match.
inline std::string encode_png(const Image& image) {
  if ((image.channels != 1 && image.channels != 3) ||
      (image.bit_depth != 8 && image.bit_depth != 16)) {
    throw Error("png: can write 1 or 3 channels at 8 or 16 bits, not " +
                std::to_string(image.channels) + " at " + std::to_string(image.bit_depth));
  }
  if (image.width <= 0 || image.height <= 0 ||
      image.samples.size() != std::size_t(image.width) * std::size_t(image.height) *
                                  std::size_t(image.channels)) {
    throw Error("png: the samples do not match the image size");
  }
  const int bytes_per_sample = image.bit_depth / 8;
  const std::size_t row_bytes = std::size_t(image.width) * std::size_t(image.channels) *
                                std::size_t(bytes_per_sample);
  std::vector<std::uint8_t> raw;  // each row: filter type 0, then big-endian samples
  raw.reserve((row_bytes + 1) * std::size_t(image.height));
  const std::size_t per_row = std::size_t(image.width) * std::size_t(image.channels);
  for (std::size_t r = 0; r < std::size_t(image.height); ++r) {
    raw.push_back(0);
    for (std::size_t k = 0; k < per_row; ++k) {
      const std::uint16_t s = image.samples[r * per_row + k];
      if (bytes_per_sample == 2) raw.push_back(static_cast<std::uint8_t>(s >> 8));
      raw.push_back(static_cast<std::uint8_t>(s & 0xff));
    }
  }
  if (raw.size() > static_cast<std::size_t>(INT_MAX)) throw Error("png: image too large");
  int compressed_length = 0;
  std::unique_ptr<unsigned char, void (*)(void*)> compressed(
      stbi_zlib_compress(raw.data(), static_cast<int>(raw.size()), &compressed_length, 8), std::free);
  if (!compressed) throw Error("png: compression failed");

  std::string out = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  detail::append_be32(ihdr, static_cast<std::uint32_t>(image.width));
  detail::append_be32(ihdr, static_cast<std::uint32_t>(image.height));
  ihdr += static_cast<char>(image.bit_depth);
  ihdr += static_cast<char>(image.channels == 1 ? 0 : 2);  // colour type: grey or RGB
  ihdr.append(3, '\0');                                    // deflate, adaptive filter, no interlace
  detail::append_png_chunk(out, "IHDR", ihdr);
  detail::append_png_chunk(
      out, "IDAT",
      {reinterpret_cast<const char*>(compressed.get()), static_cast<std::size_t>(compressed_length)});
  detail::append_png_chunk(out, "IEND", {});
  return out;
}

/// Encodes and writes a PNG file atomically.
inline void write_png(const std::filesystem::path& path, const Image& image) {
  detail::write_file_atomically(path, encode_png(image));
}

}  // namespace lmp
