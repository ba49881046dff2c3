// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include <lmp/terrain/heightmap_io.hpp>

#include "fixtures/temp_dir.hpp"

namespace {

// 3 rows x 4 columns, all heights distinct, so that any flip or transpose shows.
lmp::Heightmap small_map() {
  lmp::HeightArray h(3, 4);
  h << 0.0f, 0.1f, 0.2f, 0.3f,   // row 0: smallest y
      0.4f, 0.5f, 0.6f, 0.7f,    //
      0.8f, 0.9f, 1.0f, 0.05f;   // row 2: largest y
  return lmp::Heightmap(h, 0.25, {1.0, -2.0});
}

}  // namespace

TEST_CASE("heightmap files: PNG top row is the largest y, values scale to metres") {
  const lmp::Heightmap map = small_map();
  const lmp::HeightmapFileOptions options{.resolution = 0.25, .origin = {1.0, -2.0}, .height_scale = 2.0,
                                          .height_offset = -0.5, .bit_depth = 16};
  const lmp::Image image = lmp::heightmap_to_image(map, options, "m.png");
  // The image's first row is the map's last row (largest y); grey = (h - offset) / scale * 65535.
  CHECK(image.samples[0] == std::lround((0.8 + 0.5) / 2.0 * 65535));
  CHECK(image.samples[3] == std::lround((0.05 + 0.5) / 2.0 * 65535));
  CHECK(image.samples[8] == std::lround((0.0 + 0.5) / 2.0 * 65535));
  const lmp::Heightmap back = lmp::heightmap_from_image(image, options, "m.png");
  CHECK((back.heights() - map.heights()).abs().maxCoeff() < 2.0 / 65535);
  CHECK(back.origin() == map.origin());
  CHECK(back.resolution() == 0.25);
}

TEST_CASE("heightmap files: .png (8 and 16 bit) and .npy round trip through files") {
  lmp::test::TempDir dir;
  const lmp::Heightmap map = small_map();
  const lmp::HeightmapFileOptions options{.resolution = 0.25, .origin = {1.0, -2.0}, .height_scale = 1.0};
  lmp::write_heightmap(dir / "m.npy", map, options);
  CHECK((lmp::read_heightmap(dir / "m.npy", options).heights() == map.heights()).all());
  lmp::write_heightmap(dir / "m16.png", map, options);
  CHECK((lmp::read_heightmap(dir / "m16.png", options).heights() - map.heights()).abs().maxCoeff() <= 0.5 / 65535 + 1e-7);
  auto eight = options;
  eight.bit_depth = 8;
  lmp::write_heightmap(dir / "m8.PNG", map, eight);
  CHECK(lmp::read_png(dir / "m8.PNG").bit_depth == 8);
  CHECK((lmp::read_heightmap(dir / "m8.PNG", options).heights() - map.heights()).abs().maxCoeff() <= 0.5 / 255 + 1e-7);
}

TEST_CASE("heightmap files: bad input names the file and the problem") {
  lmp::test::TempDir dir;
  const lmp::HeightmapFileOptions options{.resolution = 0.1};
  const lmp::Heightmap map = small_map();
  auto read = [&](const std::string& name) { return lmp::read_heightmap(dir / name, options); };
  auto fails_with = [&](const std::string& name, const char* message) {
    CAPTURE(name);
    CHECK_THROWS_WITH_AS(read(name), doctest::Contains(message), lmp::Error);
    CHECK_THROWS_WITH_AS(read(name), doctest::Contains(name.c_str()), lmp::Error);
  };

  // NaN and infinite heights.
  lmp::write_npy(dir / "nan.npy", std::vector<std::size_t>{2, 2}, std::vector<float>{0, NAN, 0, 0});
  fails_with("nan.npy", "row 0, column 1");
  lmp::write_npy(dir / "inf.npy", std::vector<std::size_t>{1, 2}, std::vector<float>{0, INFINITY});
  fails_with("inf.npy", "finite");
  // Zero-sized maps and wrong ranks.
  lmp::write_npy(dir / "empty.npy", std::vector<std::size_t>{0, 5}, std::vector<float>{});
  fails_with("empty.npy", "zero-sized");
  lmp::write_npy(dir / "rank3.npy", std::vector<std::size_t>{1, 2, 2}, std::vector<float>{0, 0, 0, 0});
  fails_with("rank3.npy", "2 dimensions");
  // Truncated and corrupt files.
  lmp::write_heightmap(dir / "ok.npy", map, {.resolution = 0.25});
  const std::string npy = lmp::test::read_bytes(dir / "ok.npy");
  lmp::test::write_bytes(dir / "truncated.npy", npy.substr(0, npy.size() - 3));
  fails_with("truncated.npy", "truncated");
  lmp::write_heightmap(dir / "ok.png", map, {.resolution = 0.25});
  const std::string png = lmp::test::read_bytes(dir / "ok.png");
  lmp::test::write_bytes(dir / "truncated.png", png.substr(0, png.size() / 2));
  fails_with("truncated.png", "corrupt PNG");
  lmp::test::write_bytes(dir / "text.png", "hello");
  fails_with("text.png", "not a PNG");
  lmp::test::write_bytes(dir / "text.npy", "hello");
  fails_with("text.npy", "not an .npy");
  lmp::test::write_bytes(dir / "zero.npy", "");
  fails_with("zero.npy", "not an .npy");
  // Colour PNGs, unsupported formats, missing files.
  lmp::write_png(dir / "rgb.png", lmp::Image{2, 2, 3, 8, std::vector<std::uint16_t>(12, 5)});
  fails_with("rgb.png", "greyscale");
  lmp::test::write_bytes(dir / "map.tif", "II*");
  fails_with("map.tif", "unsupported heightmap format");
  fails_with("missing.npy", "cannot open");
  // A non-positive resolution or PNG scale.
  CHECK_THROWS_WITH_AS(lmp::read_heightmap(dir / "ok.npy", {.resolution = 0}), doctest::Contains("resolution"), lmp::Error);
  CHECK_THROWS_WITH_AS(lmp::read_heightmap(dir / "ok.npy", {.resolution = -0.1}), doctest::Contains("ok.npy"), lmp::Error);
  CHECK_THROWS_WITH_AS(lmp::read_heightmap(dir / "ok.png", {.resolution = 0.1, .height_scale = 0}),
                       doctest::Contains("height scale"), lmp::Error);
  // Heights that a PNG of that scale cannot hold; the existing file stays as it was.
  CHECK_THROWS_WITH_AS(lmp::write_heightmap(dir / "ok.png", map, {.resolution = 0.25, .height_scale = 0.5}),
                       doctest::Contains("outside the PNG range"), lmp::Error);
  CHECK(lmp::test::read_bytes(dir / "ok.png") == png);
}
