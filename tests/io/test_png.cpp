// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include <lmp/io/png.hpp>

#include "fixtures/temp_dir.hpp"

namespace {

lmp::Image gradient(int width, int height, int channels, int bit_depth) {
  lmp::Image image{width, height, channels, bit_depth, {}};
  const int max = (1 << bit_depth) - 1;
  for (int i = 0; i < width * height * channels; ++i) {
    image.samples.push_back(static_cast<std::uint16_t>((i * 7919) % (max + 1)));
  }
  return image;
}

lmp::Image decode(const std::string& bytes) {
  return lmp::decode_png({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "x.png");
}

void put_be32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s[at + std::size_t(k)] = char((v >> (24 - 8 * k)) & 0xff);
}

}  // namespace

TEST_CASE("png: lmp's encoder and stb's decoder agree, 8 and 16 bits, grey and RGB") {
  for (const int channels : {1, 3}) {
    for (const int depth : {8, 16}) {
      CAPTURE(channels);
      CAPTURE(depth);
      const lmp::Image image = gradient(37, 23, channels, depth);  // odd sizes: no row padding luck
      const lmp::Image back = decode(lmp::encode_png(image));
      CHECK(back.width == 37);
      CHECK(back.height == 23);
      CHECK(back.channels == channels);
      CHECK(back.bit_depth == depth);
      CHECK(back.samples == image.samples);
    }
  }
}

TEST_CASE("png: reads what stb's own writer writes (an independent encoder)") {
  const lmp::Image image = gradient(9, 5, 1, 8);
  std::vector<unsigned char> pixels(image.samples.begin(), image.samples.end());
  int length = 0;
  unsigned char* png = stbi_write_png_to_mem(pixels.data(), 9, 9, 5, 1, &length);
  REQUIRE(png);
  const std::string bytes(reinterpret_cast<const char*>(png), std::size_t(length));
  std::free(png);
  CHECK(decode(bytes).samples == image.samples);
}

TEST_CASE("png: corrupt files are rejected with a message naming the file") {
  const std::string ok = lmp::encode_png(gradient(16, 16, 1, 16));
  std::string zero_width = ok;
  put_be32(zero_width, 16, 0);
  std::string huge = ok;
  put_be32(huge, 16, 100000);
  put_be32(huge, 20, 100000);
  std::string garbage = ok;
  for (std::size_t i = 45; i < 70; ++i) garbage[i] = char(0xa5);  // inside the IDAT's deflate stream
  const struct {
    const char* what;
    std::string bytes;
    const char* message;
  } cases[] = {
      {"empty", "", "not a PNG"},
      {"another format", "GIF89a......", "not a PNG"},
      {"signature only", ok.substr(0, 8), "corrupt PNG"},
      {"truncated", ok.substr(0, ok.size() / 2), "corrupt PNG"},
      {"zero width", zero_width, "corrupt PNG"},
      {"huge", huge, "corrupt PNG"},
      {"garbage data", garbage, "corrupt PNG"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.what);
    CHECK_THROWS_WITH_AS(decode(c.bytes), doctest::Contains(c.message), lmp::Error);
    CHECK_THROWS_WITH_AS(decode(c.bytes), doctest::Contains("x.png"), lmp::Error);
  }
}

TEST_CASE("png: the encoder refuses what it cannot write") {
  CHECK_THROWS_AS(lmp::encode_png(gradient(4, 4, 2, 8)), lmp::Error);
  CHECK_THROWS_AS(lmp::encode_png(gradient(4, 4, 1, 4)), lmp::Error);
  lmp::Image short_image = gradient(4, 4, 1, 8);
  short_image.samples.pop_back();
  CHECK_THROWS_AS(lmp::encode_png(short_image), lmp::Error);
}

TEST_CASE("png: files round trip through write_png and read_png") {
  lmp::test::TempDir dir;
  const lmp::Image image = gradient(5, 3, 3, 8);
  lmp::write_png(dir / "a.png", image);
  CHECK(lmp::read_png(dir / "a.png").samples == image.samples);
  CHECK_THROWS_WITH_AS(lmp::read_png(dir / "none.png"), doctest::Contains("none.png: cannot open"), lmp::Error);
}

TEST_CASE("png: chunks are checked before stb sees them") {
  const std::string ok = lmp::encode_png(gradient(6, 4, 1, 8));
  std::string bad_crc = ok;
  bad_crc[bad_crc.size() - 13] ^= 0x01;  // the last byte of the IDAT chunk's CRC
  CHECK_THROWS_WITH_AS(decode(bad_crc), doctest::Contains("chunk 'IDAT' fails its CRC check"), lmp::Error);
  std::string no_end = ok.substr(0, ok.size() - 12);  // IEND removed
  CHECK_THROWS_WITH_AS(decode(no_end), doctest::Contains("truncated before IEND"), lmp::Error);
  // An empty IDAT chunk is legal (and once made stb pass a null pointer to memcpy).
  const std::size_t idat = ok.find("IDAT") - 4;
  const std::string empty_idat = std::string("\0\0\0\0IDAT", 8) + "\x35\xaf\x06\x1e";  // CRC of "IDAT"
  const std::string with_empty = ok.substr(0, idat) + empty_idat + ok.substr(idat);
  CHECK(decode(with_empty).samples == gradient(6, 4, 1, 8).samples);
}
