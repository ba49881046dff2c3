// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include <lmp/io/png.hpp>

namespace lmp {

using Rgb = std::array<double, 3>;

namespace detail {
/// A 5 x 7 pixel font: each glyph is 7 rows of 5 bits (bit 4 = leftmost column).
inline const std::array<std::uint8_t, 7>* glyph(char c) {
  static const std::string_view chars = "0123456789.-+%/()=:,ABCDEFGHIJKLMNOPQRSTUVWXYZ ";
  static const std::array<std::array<std::uint8_t, 7>, 47> glyphs{{
      {14, 17, 19, 21, 25, 17, 14}, {4, 12, 4, 4, 4, 4, 14},   {14, 17, 1, 2, 4, 8, 31},   {31, 2, 4, 2, 1, 17, 14},
      {2, 6, 10, 18, 31, 2, 2},     {31, 16, 30, 1, 1, 17, 14}, {6, 8, 16, 30, 17, 17, 14}, {31, 1, 2, 4, 8, 8, 8},
      {14, 17, 17, 14, 17, 17, 14}, {14, 17, 17, 15, 1, 2, 12}, {0, 0, 0, 0, 0, 12, 12},    {0, 0, 0, 31, 0, 0, 0},
      {0, 4, 4, 31, 4, 4, 0},       {24, 25, 2, 4, 8, 19, 3},   {1, 1, 2, 4, 8, 16, 16},    {2, 4, 8, 8, 8, 4, 2},
      {8, 4, 2, 2, 2, 4, 8},        {0, 0, 31, 0, 31, 0, 0},    {0, 12, 12, 0, 12, 12, 0},  {0, 0, 0, 0, 12, 4, 8},
      {14, 17, 17, 31, 17, 17, 17}, {30, 17, 17, 30, 17, 17, 30}, {14, 17, 16, 16, 16, 17, 14}, {28, 18, 17, 17, 17, 18, 28},
      {31, 16, 16, 30, 16, 16, 31}, {31, 16, 16, 30, 16, 16, 16}, {14, 17, 16, 23, 17, 17, 15}, {17, 17, 17, 31, 17, 17, 17},
      {14, 4, 4, 4, 4, 4, 14},      {7, 2, 2, 2, 2, 18, 12},    {17, 18, 20, 24, 20, 18, 17}, {16, 16, 16, 16, 16, 16, 31},
      {17, 27, 21, 21, 17, 17, 17}, {17, 17, 25, 21, 19, 17, 17}, {14, 17, 17, 17, 17, 17, 14}, {30, 17, 17, 30, 16, 16, 16},
      {14, 17, 17, 17, 21, 18, 13}, {30, 17, 17, 30, 20, 18, 17}, {15, 16, 16, 14, 1, 1, 30},   {31, 4, 4, 4, 4, 4, 4},
      {17, 17, 17, 17, 17, 17, 14}, {17, 17, 17, 17, 17, 10, 4},  {17, 17, 17, 21, 21, 21, 10}, {17, 17, 10, 4, 10, 17, 17},
      {17, 17, 10, 4, 4, 4, 4},     {31, 1, 2, 4, 8, 16, 31},     {0, 0, 0, 0, 0, 0, 0},
  }};
  const auto k = chars.find(char(std::toupper(static_cast<unsigned char>(c))));
  return k == std::string_view::npos ? nullptr : &glyphs[k];
}
}  // namespace detail

/// A chart: an RGB picture with a plot area mapped to [x0, x1] x [y0, y1], axes with ticks and
/// numbers, a title and axis names, and primitives in data coordinates. Text is upper case.
class Chart {
 public:
  Chart(int width, int height, double x0, double x1, double y0, double y1)
      : image_{width, height, 3, 8, std::vector<std::uint16_t>(std::size_t(width) * std::size_t(height) * 3, 255)},
        x0_(x0), x1_(x1), y0_(y0), y1_(y1) {}

  [[nodiscard]] const Image& image() const { return image_; }

  /// Frame, ticks every `dx` / `dy` with their values, the title and the axis names.
  void axes(const std::string& title, const std::string& x_name, const std::string& y_name, double dx, double dy) {
    const Rgb grey{0.85, 0.85, 0.85}, black{0, 0, 0};
    for (double x = std::ceil(x0_ / dx) * dx; x <= x1_ + 1e-9; x += dx) {
      line(x, y0_, x, y1_, grey, 1);
      text(px(x) - 3.0 * double(number(x).size()), bottom() + 6, number(x), black);
    }
    for (double y = std::ceil(y0_ / dy) * dy; y <= y1_ + 1e-9; y += dy) {
      line(x0_, y, x1_, y, grey, 1);
      text(left() - 8 - 6.0 * double(number(y).size()), py(y) - 3, number(y), black);
    }
    for (const auto& [a, b, c, d] : {std::array{x0_, y0_, x1_, y0_}, std::array{x0_, y1_, x1_, y1_},
                                     std::array{x0_, y0_, x0_, y1_}, std::array{x1_, y0_, x1_, y1_}}) {
      line(a, b, c, d, black, 1);
    }
    text(left(), 12, title, black, 2);
    text((left() + right()) / 2 - 3.0 * double(x_name.size()), bottom() + 22, x_name, black);
    text(6, top() - 16, y_name, black);
  }

  void line(double xa, double ya, double xb, double yb, const Rgb& rgb, double width) {
    const double ax = px(xa), ay = py(ya), bx = px(xb), by = py(yb);
    const int steps = std::max(1, int(std::ceil(2 * std::hypot(bx - ax, by - ay))));
    for (int k = 0; k <= steps; ++k) {
      const double t = double(k) / steps;
      disc(ax + t * (bx - ax), ay + t * (by - ay), width / 2, rgb, 1);
    }
  }
  void point(double x, double y, double radius, const Rgb& rgb, double opacity = 1) { disc(px(x), py(y), radius, rgb, opacity); }
  /// A filled rectangle between data coordinates.
  void bar(double xa, double ya, double xb, double yb, const Rgb& rgb, double opacity = 1) {
    for (int y = int(std::min(py(ya), py(yb))); y <= int(std::max(py(ya), py(yb))); ++y) {
      for (int x = int(std::min(px(xa), px(xb))); x <= int(std::max(px(xa), px(xb))); ++x) blend(x, y, rgb, opacity);
    }
  }
  /// Text at pixel (x, y) (top left), `scale` pixels per font pixel.
  void text(double x, double y, const std::string& s, const Rgb& rgb, int scale = 1) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto* g = detail::glyph(s[i]);
      if (!g) continue;
      for (int r = 0; r < 7; ++r) {
        for (int c = 0; c < 5; ++c) {
          if (!((*g)[std::size_t(r)] >> (4 - c) & 1)) continue;
          for (int a = 0; a < scale; ++a) {
            for (int b = 0; b < scale; ++b) {
              blend(int(x) + (int(i) * 6 + c) * scale + b, int(y) + r * scale + a, rgb, 1);
            }
          }
        }
      }
    }
  }
  [[nodiscard]] double px(double x) const { return left() + (x - x0_) / (x1_ - x0_) * (right() - left()); }
  [[nodiscard]] double py(double y) const { return bottom() - (y - y0_) / (y1_ - y0_) * (bottom() - top()); }

 private:
  [[nodiscard]] double left() const { return 70; }
  [[nodiscard]] double right() const { return image_.width - 20.0; }
  [[nodiscard]] double top() const { return 50; }
  [[nodiscard]] double bottom() const { return image_.height - 45.0; }
  static std::string number(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
    return b;
  }
  void disc(double cx, double cy, double radius, const Rgb& rgb, double opacity) {
    const double r = std::max(radius, 0.5);
    for (int y = int(std::floor(cy - r)); y <= int(std::ceil(cy + r)); ++y) {
      for (int x = int(std::floor(cx - r)); x <= int(std::ceil(cx + r)); ++x) {
        if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) <= r) blend(x, y, rgb, opacity);
      }
    }
  }
  void blend(int x, int y, const Rgb& rgb, double opacity) {
    if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return;
    const std::size_t i = (std::size_t(y) * std::size_t(image_.width) + std::size_t(x)) * 3;
    for (std::size_t k = 0; k < 3; ++k) {
      auto& s = image_.samples[i + k];
      s = std::uint16_t(std::clamp((1 - opacity) * s + opacity * 255 * rgb[k], 0.0, 255.0));
    }
  }

  Image image_;
  double x0_, x1_, y0_, y1_;
};

}  // namespace lmp
