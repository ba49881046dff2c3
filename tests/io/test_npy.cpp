// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <lmp/io/npy.hpp>

#include "fixtures/skip.hpp"
#include "fixtures/temp_dir.hpp"

namespace {

// A hand-written .npy file, independent of lmp's writer: magic, version, header, data.
std::string npy_bytes(const std::string& dict, const std::string& data, char major = 1) {
  std::string header = dict;
  const std::size_t prefix = major == 1 ? 10 : 12;
  header.append((64 - (prefix + header.size() + 1) % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += major;
  out += '\0';
  out += char(header.size() & 0xff);
  out += char((header.size() >> 8) & 0xff);
  if (major > 1) out.append(2, '\0');
  return out + header + data;
}

template <class T>
std::string raw(std::initializer_list<T> values, bool big_endian = false) {
  std::string s;
  for (T v : values) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_endian == (std::endian::native == std::endian::little)) std::reverse(b, b + sizeof(T));
    s.append(b, sizeof(T));
  }
  return s;
}

lmp::NpyArray parse(const std::string& bytes) {
  return lmp::parse_npy({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "x.npy");
}

std::string with_byte(std::string bytes, std::size_t at, char value) {
  bytes[at] = value;
  return bytes;
}

}  // namespace

TEST_CASE("npy: reads float32 and float64, both byte orders, versions 1 to 3") {
  const auto a = parse(npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }",
                                 raw<float>({1, 2, 3, 4, 5, 6.5f})));
  CHECK(a.shape == std::vector<std::size_t>{2, 3});
  CHECK(a.data == std::vector<float>{1, 2, 3, 4, 5, 6.5f});
  const auto b = parse(npy_bytes("{'descr': '>f8', 'fortran_order': False, 'shape': (3,)}",
                                 raw<double>({0.25, -1, 1e10}, true), 2));
  CHECK(b.shape == std::vector<std::size_t>{3});
  CHECK(b.data == std::vector<float>{0.25f, -1.0f, 1e10f});
  const auto c = parse(npy_bytes("{\"shape\": (), \"fortran_order\": False, \"descr\": \"<f4\"}", raw<float>({7}), 3));
  CHECK(c.shape.empty());
  CHECK(c.data == std::vector<float>{7});
  const auto empty = parse(npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (0, 4), }", ""));
  CHECK(empty.data.empty());
}

TEST_CASE("npy: lmp's writer produces what the reader and the format expect") {
  const std::size_t shape[] = {2, 2, 3};
  std::vector<float> data(12);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = float(i) * 0.5f - 2.0f;
  const std::string bytes = lmp::encode_npy(shape, data);
  CHECK(bytes.substr(0, 8) == std::string("\x93NUMPY\x01\x00", 8));
  CHECK((bytes.size() - 12 * 4) % 64 == 0);  // data aligned as numpy aligns it
  CHECK(bytes.find("'shape': (2, 2, 3)") != std::string::npos);
  const auto back = parse(bytes);
  CHECK(back.shape == std::vector<std::size_t>(shape, shape + 3));
  CHECK(back.data == data);
  const std::size_t one[] = {3};
  CHECK(lmp::encode_npy(one, std::vector<float>{1, 2, 3}).find("'shape': (3,)") != std::string::npos);
  CHECK_THROWS_AS(lmp::encode_npy(one, std::vector<float>{1, 2}), lmp::Error);
}

TEST_CASE("npy: malformed files are rejected with a message naming the problem") {
  const std::string ok_dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2), }";
  const std::string ok_data = raw<float>({1, 2, 3, 4});
  const std::string ok = npy_bytes(ok_dict, ok_data);
  const struct {
    const char* what;
    std::string bytes;
    const char* message;
  } cases[] = {
      {"empty file", "", "bad magic"},
      {"not npy", "P5 2 2 255\n....", "bad magic"},
      {"version 4", with_byte(ok, 6, 4), "version 4"},
      {"header length past the end", with_byte(ok, 9, 0x7f), "truncated"},
      {"truncated header", ok.substr(0, 30), "truncated"},
      {"truncated data", npy_bytes(ok_dict, ok_data.substr(0, 10)), "truncated"},
      {"trailing data", npy_bytes(ok_dict, ok_data + "xx"), "trailing"},
      {"int32", npy_bytes("{'descr': '<i4', 'fortran_order': False, 'shape': (2, 2), }", ok_data), "'<i4'"},
      {"float16", npy_bytes("{'descr': '<f2', 'fortran_order': False, 'shape': (2, 4), }", ok_data), "'<f2'"},
      {"object", npy_bytes("{'descr': '|O', 'fortran_order': False, 'shape': (2, 2), }", ok_data), "dtype"},
      {"fortran", npy_bytes("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 2), }", ok_data), "Fortran"},
      {"missing key", npy_bytes("{'descr': '<f4', 'shape': (2, 2), }", ok_data), "needs"},
      {"repeated key", npy_bytes("{'descr': '<f4', 'descr': '<f4', 'fortran_order': False, 'shape': (4,)}", ok_data), "repeated"},
      {"unknown key", npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (4,), 'x': 1}", ok_data), "'x'"},
      {"negative dim", npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (-4,), }", ok_data), "dimension"},
      {"huge dims", npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999, 99999999999, 9999999), }", ok_data), "too large"},
      {"overflowing dim", npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (999999999999999999999999,), }", ok_data), "too large"},
      {"unterminated", npy_bytes("{'descr': '<f4", ok_data), "unterminated"},
      {"no brace", npy_bytes("'descr': '<f4'", ok_data), "expected '{'"},
      {"junk after", npy_bytes(ok_dict + " x", ok_data), "after the dictionary"},
      {"bad bool", npy_bytes("{'descr': '<f4', 'fortran_order': false, 'shape': (4,)}", ok_data), "True or False"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.what);
    CHECK_THROWS_WITH_AS(parse(c.bytes), doctest::Contains(c.message), lmp::Error);
    CHECK_THROWS_WITH_AS(parse(c.bytes), doctest::Contains("x.npy"), lmp::Error);
  }
}

TEST_CASE("npy: files are read and written atomically") {
  lmp::test::TempDir dir;
  const std::size_t shape[] = {3};
  const std::vector<float> data{1, 2, 3};
  lmp::write_npy(dir / "a.npy", shape, data);
  CHECK(lmp::read_npy(dir / "a.npy").data == data);
  CHECK_THROWS_WITH_AS(lmp::read_npy(dir / "missing.npy"), doctest::Contains("missing.npy: cannot open"), lmp::Error);
  CHECK_THROWS_WITH_AS(lmp::read_npy(dir.path()), doctest::Contains("directory"), lmp::Error);
  // A failed write leaves the old file as it was and no temporary file behind.
  const std::vector<float> wrong{1, 2};
  CHECK_THROWS_AS(lmp::write_npy(dir / "a.npy", shape, wrong), lmp::Error);
  CHECK(lmp::read_npy(dir / "a.npy").data == data);
  CHECK_THROWS_AS(lmp::write_npy(dir / "no-such-folder" / "b.npy", shape, data), lmp::Error);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++files;
  CHECK(files == 1);
}

TEST_CASE("npy: round trip through Debian's numpy") {
  const char* python = std::getenv("LMP_PYTHON");
  if (!python || !*python || std::system((std::string(python) + " -c 'import numpy' 2>/dev/null").c_str()) != 0) {
    lmp::test::skip("npy: numpy not available (LMP_PYTHON unset or without numpy): no round trip through numpy");
    return;
  }
  lmp::test::TempDir dir;
  const std::string from_numpy = (dir / "from_numpy.npy").string(), from_lmp = (dir / "from_lmp.npy").string();
  // numpy writes float64 and big-endian float32; lmp reads both.
  const std::string write = std::string(python) + " -c \"import numpy as np; a = np.arange(12, dtype=np.float64)."
                            "reshape(3, 4) / 8 - 0.5; np.save('" + from_numpy + "', a); "
                            "np.save('" + from_numpy + ".be.npy', a.astype('>f4'))\"";
  REQUIRE(std::system(write.c_str()) == 0);
  for (const std::string& name : {from_numpy, from_numpy + ".be.npy"}) {
    CAPTURE(name);
    const auto a = lmp::read_npy(name);
    REQUIRE(a.shape == std::vector<std::size_t>{3, 4});
    for (std::size_t i = 0; i < 12; ++i) CHECK(a.data[i] == doctest::Approx(double(i) / 8 - 0.5));
  }
  // lmp writes; numpy reads and checks dtype, shape and values.
  const std::size_t shape[] = {2, 3};
  lmp::write_npy(from_lmp, shape, std::vector<float>{0.5f, 1, 1.5f, -2, 1e-3f, 7});
  const std::string check = std::string(python) + " -c \"import numpy as np; a = np.load('" + from_lmp +
                            "'); assert a.dtype == np.float32 and a.shape == (2, 3), (a.dtype, a.shape); "
                            "assert np.array_equal(a, np.array([[0.5, 1, 1.5], [-2, 1e-3, 7]], np.float32)), a\"";
  CHECK(std::system(check.c_str()) == 0);
}
