// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <lmp/detail/file.hpp>
#include <lmp/error.hpp>

namespace lmp {

/// A float32 array read from or written to NumPy's .npy format, C order.
struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<float> data;  ///< prod(shape) values, last index fastest
};

namespace detail {

/// A strict reader of the header dictionary of an .npy file, e.g.
/// "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }". Anything else is an error.
class NpyHeaderParser {
 public:
  NpyHeaderParser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  struct Header {
    std::string descr;
    bool fortran_order = false;
    std::vector<std::size_t> shape;
  };

  Header parse() {
    Header h;
    bool seen_descr = false, seen_order = false, seen_shape = false;
    expect('{');
    while (true) {
      skip_spaces();
      if (peek() == '}') break;
      const std::string key = string_literal();
      expect(':');
      if (key == "descr" && !seen_descr) {
        h.descr = string_literal();
        seen_descr = true;
      } else if (key == "fortran_order" && !seen_order) {
        h.fortran_order = boolean();
        seen_order = true;
      } else if (key == "shape" && !seen_shape) {
        h.shape = tuple();
        seen_shape = true;
      } else {
        fail("unexpected or repeated key '" + key + "'");
      }
      skip_spaces();
      if (peek() == ',') {
        ++pos_;
      } else if (peek() != '}') {
        fail("expected ',' or '}'");
      }
    }
    ++pos_;
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\n')) ++pos_;
    if (pos_ != text_.size()) fail("unexpected characters after the dictionary");
    if (!seen_descr || !seen_order || !seen_shape) {
      fail("the header needs 'descr', 'fortran_order' and 'shape'");
    }
    return h;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(name_ + ": malformed .npy header (" + what + " at character " +
                std::to_string(pos_) + ")");
  }
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void skip_spaces() {
    while (peek() == ' ') ++pos_;
  }
  void expect(char ch) {
    skip_spaces();
    if (peek() != ch) fail(std::string("expected '") + ch + "'");
    ++pos_;
  }
  std::string string_literal() {
    skip_spaces();
    const char quote = peek();
    if (quote != '\'' && quote != '"') fail("expected a quoted string");
    const std::size_t end = text_.find(quote, pos_ + 1);
    if (end == std::string_view::npos) fail("unterminated string");
    std::string s(text_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return s;
  }
  bool boolean() {
    skip_spaces();
    if (text_.substr(pos_, 4) == "True") return pos_ += 4, true;
    if (text_.substr(pos_, 5) == "False") return pos_ += 5, false;
    fail("expected True or False");
  }
  std::vector<std::size_t> tuple() {
    std::vector<std::size_t> values;
    expect('(');
    while (true) {
      skip_spaces();
      if (peek() == ')') break;
      if (peek() < '0' || peek() > '9') fail("expected a dimension");
      std::size_t v = 0;
      while (peek() >= '0' && peek() <= '9') {
        const auto digit = static_cast<std::size_t>(peek() - '0');
        if (v > (std::numeric_limits<std::size_t>::max() - digit) / 10) fail("dimension too large");
        v = v * 10 + digit;
        ++pos_;
      }
      values.push_back(v);
      skip_spaces();
      if (peek() == ',') {
        ++pos_;
      } else if (peek() != ')') {
        fail("expected ',' or ')'");
      }
    }
    ++pos_;
    return values;
  }

  std::string_view text_;
  std::string name_;
  std::size_t pos_ = 0;
};

/// Reverses the bytes of an unsigned integer (std::byteswap is C++23).
template <class U>
constexpr U byteswap(U v) {
  U r = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i, v >>= 8) r = static_cast<U>((r << 8) | (v & 0xff));
  return r;
}

template <class T>
T load_scalar(const std::uint8_t* p, bool swap) {
  using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  Bits bits;
  std::memcpy(&bits, p, sizeof bits);
  if (swap) bits = byteswap(bits);
  return std::bit_cast<T>(bits);
}

}  // namespace detail

/// Parses an .npy file's bytes (versions 1.0 to 3.0) holding float32 or float64 in C order,
/// either byte order; float64 values are rounded to float32. `name` labels error messages.
/// \throws lmp::Error naming the problem: bad magic, unsupported version, malformed header,
/// another dtype, Fortran order, a size that does not match the shape.
inline NpyArray parse_npy(std::span<const std::uint8_t> bytes, const std::string& name) {
  static constexpr std::uint8_t magic[] = {0x93, 'N', 'U', 'M', 'P', 'Y'};
  if (bytes.size() < 10 || std::memcmp(bytes.data(), magic, sizeof magic) != 0) {
    throw Error(name + ": not an .npy file (bad magic)");
  }
  const unsigned major = bytes[6];
  if (major < 1 || major > 3) {
    throw Error(name + ": unsupported .npy version " + std::to_string(major) + "." +
                std::to_string(bytes[7]));
  }
  const std::size_t prefix = major == 1 ? 10 : 12;
  if (bytes.size() < prefix) throw Error(name + ": truncated .npy header");
  std::size_t header_length = bytes[8] | (std::size_t{bytes[9]} << 8);
  if (major > 1) header_length |= (std::size_t{bytes[10]} << 16) | (std::size_t{bytes[11]} << 24);
  if (bytes.size() - prefix < header_length) throw Error(name + ": truncated .npy header");
  const std::string_view text(reinterpret_cast<const char*>(bytes.data() + prefix), header_length);
  const auto header = detail::NpyHeaderParser(text, name).parse();

  const std::string& d = header.descr;
  const bool is_float = d.size() == 3 && (d[0] == '<' || d[0] == '>' || d[0] == '=') &&
                        d[1] == 'f' && (d[2] == '4' || d[2] == '8');
  if (!is_float) {
    throw Error(name + ": unsupported dtype '" + d + "'; expected float32 or float64 ('<f4', '<f8')");
  }
  if (header.fortran_order) {
    throw Error(name + ": Fortran-ordered array; save it in C order (numpy.ascontiguousarray)");
  }
  const std::size_t width = d[2] == '4' ? 4 : 8;
  const bool swap = (d[0] == '>') != (std::endian::native == std::endian::big);
  std::size_t count = 1;
  for (std::size_t dim : header.shape) {
    if (dim != 0 && count > std::numeric_limits<std::size_t>::max() / width / dim) {
      throw Error(name + ": shape too large");
    }
    count *= dim;
  }
  const std::size_t payload = bytes.size() - prefix - header_length;
  if (payload != count * width) {
    throw Error(name + ": " + (payload < count * width ? "truncated" : "trailing bytes in") +
                " data: the shape needs " + std::to_string(count * width) + " bytes, the file has " +
                std::to_string(payload));
  }
  NpyArray array{header.shape, std::vector<float>(count)};
  const std::uint8_t* p = bytes.data() + prefix + header_length;
  for (std::size_t i = 0; i < count; ++i, p += width) {
    array.data[i] = width == 4 ? detail::load_scalar<float>(p, swap)
                               : static_cast<float>(detail::load_scalar<double>(p, swap));
  }
  return array;
}

/// Reads an .npy file; see parse_npy. \throws lmp::Error naming the file and the problem.
inline NpyArray read_npy(const std::filesystem::path& path) {
  const auto bytes = detail::read_file(path);
  return parse_npy(bytes, path.string());
}

/// The bytes of an .npy file (version 1.0, little-endian float32) holding `data` in C order.
/// \throws lmp::Error if data.size() is not the product of the shape.
inline std::string encode_npy(std::span<const std::size_t> shape, std::span<const float> data) {
  std::size_t count = 1;
  std::string dims;
  for (std::size_t dim : shape) {
    count *= dim;
    dims += std::to_string(dim) + ", ";
  }
  if (count != data.size()) {
    throw Error("npy: " + std::to_string(data.size()) + " values do not fill the shape (" + dims +
                ")");
  }
  if (shape.size() > 1) dims.erase(dims.size() - 2);  // numpy writes (3,) but (3, 4)
  else if (shape.size() == 1) dims.pop_back();
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + dims + "), }";
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');  // numpy aligns the data to 64 bytes
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  for (float v : data) {
    auto bits = std::bit_cast<std::uint32_t>(v);
    if constexpr (std::endian::native == std::endian::big) bits = detail::byteswap(bits);
    out.append(reinterpret_cast<const char*>(&bits), 4);
  }
  return out;
}

/// Writes `data` with `shape` as an .npy file, atomically (see detail::write_file_atomically).
inline void write_npy(const std::filesystem::path& path, std::span<const std::size_t> shape,
                      std::span<const float> data) {
  detail::write_file_atomically(path, encode_npy(shape, data));
}

}  // namespace lmp
