// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include <lmp/detail/file.hpp>
#include <lmp/error.hpp>
#include <lmp/io/npy.hpp>
#include <lmp/io/png.hpp>
#include <lmp/terrain/heightmap.hpp>

namespace lmp {

/// What a heightmap file does not say about itself. PNG grey value g of depth b means the
/// height offset + scale g / (2^b - 1) metres; NPY holds metres. Neither stores the resolution.
struct HeightmapFileOptions {
  double resolution = 0;                             ///< metres per cell; required
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< world position of the map's corner
  double height_scale = 1;                           ///< PNG: metres at the largest grey value
  double height_offset = 0;                          ///< PNG: metres at grey value 0
  int bit_depth = 16;                                ///< PNG writing: 8 or 16
};

namespace detail {
inline void check_height_scale(const HeightmapFileOptions& o, const std::string& name) {
  if (!std::isfinite(o.height_scale) || !(o.height_scale > 0) || !std::isfinite(o.height_offset)) {
    throw Error(name + ": the PNG height scale must be finite and positive and the offset finite");
  }
}
}  // namespace detail

/// The heightmap in a grey image; the image's top row is the map's largest y (as ROS
/// map_server reads images). \throws lmp::Error for a colour image or bad options.
inline Heightmap heightmap_from_image(const Image& image, const HeightmapFileOptions& options,
                                      const std::string& name) {
  detail::check_height_scale(options, name);
  if (image.channels != 1) {
    throw Error(name + ": has " + std::to_string(image.channels) +
                " channels; a heightmap PNG must be greyscale (1 channel, 8 or 16 bits)");
  }
  const double max_value = image.bit_depth == 16 ? 65535.0 : 255.0;
  HeightArray heights(image.height, image.width);
  for (int r = 0; r < image.height; ++r) {
    for (int c = 0; c < image.width; ++c) {
      const std::uint16_t g = image.samples[std::size_t(image.height - 1 - r) * std::size_t(image.width) +
                                            std::size_t(c)];
      heights(r, c) = static_cast<float>(options.height_offset + options.height_scale * g / max_value);
    }
  }
  try {
    return Heightmap(std::move(heights), options.resolution, options.origin);
  } catch (const Error& e) {
    throw Error(name + ": " + e.what());
  }
}

/// The heightmap as a grey image of options.bit_depth bits.
/// \throws lmp::Error naming the first height outside [offset, offset + scale].
inline Image heightmap_to_image(const Heightmap& map, const HeightmapFileOptions& options,
                                const std::string& name) {
  detail::check_height_scale(options, name);
  if (options.bit_depth != 8 && options.bit_depth != 16) {
    throw Error(name + ": PNG bit depth must be 8 or 16, got " + std::to_string(options.bit_depth));
  }
  const double max_value = options.bit_depth == 16 ? 65535.0 : 255.0;
  Image image{static_cast<int>(map.cols()), static_cast<int>(map.rows()), 1, options.bit_depth, {}};
  image.samples.resize(std::size_t(map.rows()) * std::size_t(map.cols()));
  for (Eigen::Index r = 0; r < map.rows(); ++r) {
    for (Eigen::Index c = 0; c < map.cols(); ++c) {
      const double h = map.heights()(r, c);
      const double g = std::round((h - options.height_offset) / options.height_scale * max_value);
      if (!(g >= 0 && g <= max_value)) {
        throw Error(name + ": height " + std::to_string(h) + " m at row " + std::to_string(r) +
                    ", column " + std::to_string(c) + " is outside the PNG range [" +
                    std::to_string(options.height_offset) + ", " +
                    std::to_string(options.height_offset + options.height_scale) +
                    "] m; choose another height scale or offset");
      }
      image.samples[std::size_t(map.rows() - 1 - r) * std::size_t(map.cols()) + std::size_t(c)] =
          static_cast<std::uint16_t>(g);
    }
  }
  return image;
}

/// The heightmap in a float .npy array of shape (rows, cols) holding H(r, c) in metres.
inline Heightmap heightmap_from_npy(const NpyArray& array, const HeightmapFileOptions& options,
                                    const std::string& name) {
  if (array.shape.size() != 2) {
    throw Error(name + ": a heightmap array must have 2 dimensions (rows, cols), this one has " +
                std::to_string(array.shape.size()));
  }
  if (array.shape[0] > (1u << 20) || array.shape[1] > (1u << 20)) {
    throw Error(name + ": heightmap too large");
  }
  const auto rows = static_cast<Eigen::Index>(array.shape[0]);
  const auto cols = static_cast<Eigen::Index>(array.shape[1]);
  HeightArray heights = Eigen::Map<const HeightArray>(array.data.data(), rows, cols);
  try {
    return Heightmap(std::move(heights), options.resolution, options.origin);
  } catch (const Error& e) {
    throw Error(name + ": " + e.what());
  }
}

/// The heightmap file formats, by extension (either case).
enum class HeightmapFormat { png, npy };

/// The format of a heightmap file from its name. \throws lmp::Error for other extensions.
inline HeightmapFormat heightmap_format(const std::filesystem::path& path) {
  const std::string ext = detail::lower_extension(path);
  if (ext == "png") return HeightmapFormat::png;
  if (ext == "npy") return HeightmapFormat::npy;
  throw Error(path.string() + ": unsupported heightmap format '." + ext + "'; use .png or .npy");
}

/// Reads a heightmap from a .png or .npy file. \throws lmp::Error naming the file and problem.
inline Heightmap read_heightmap(const std::filesystem::path& path,
                                const HeightmapFileOptions& options) {
  if (heightmap_format(path) == HeightmapFormat::png) return heightmap_from_image(read_png(path), options, path.string());
  return heightmap_from_npy(read_npy(path), options, path.string());
}

/// Writes a heightmap to a .png or .npy file, atomically.
inline void write_heightmap(const std::filesystem::path& path, const Heightmap& map,
                            const HeightmapFileOptions& options = {}) {
  if (heightmap_format(path) == HeightmapFormat::png) return write_png(path, heightmap_to_image(map, options, path.string()));
  const std::size_t shape[] = {std::size_t(map.rows()), std::size_t(map.cols())};
  write_npy(path, shape, {map.heights().data(), std::size_t(map.heights().size())});
}

}  // namespace lmp
