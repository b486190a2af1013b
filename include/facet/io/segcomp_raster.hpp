#pragma once
/// \file SegComp (Hoover et al. 1996) images: Sun rasterfiles (magic 0x59a66a95, big-endian
/// 32-byte header, optional colour map, rows padded to 16 bits, standard or byte-encoded RLE).
/// `.range` holds one 8- or 16-bit range value per pixel (sensor units, not metres); `.gt-seg` and
/// machine `.ms-seg` hold one region label per pixel.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::io {

/// A decoded single-channel raster.
struct SunRaster {
  std::uint32_t width = 0, height = 0;
  std::uint32_t depth = 8;              ///< bits per pixel: 8 or 16 (1-bit and 24/32-bit are refused)
  std::vector<std::uint32_t> pixels;    ///< row-major
};

/// Decodes a Sun rasterfile. Throws FormatError naming `name` and the byte offset.
SunRaster ParseSunRaster(std::string_view bytes, const std::string& name);
SunRaster ReadSunRaster(const std::filesystem::path& path);
/// Encodes an 8- or 16-bit raster (standard type, no colour map); written atomically.
std::string EncodeSunRaster(const SunRaster& raster);
void WriteSunRaster(const std::filesystem::path& path, const SunRaster& raster);

/// A SegComp image as an organized cloud: for `.gt-seg` / `.ms-seg` the pixel values become
/// `labels` (0 = unlabelled) and points are placed on the pixel grid (x = column, y = row, z = 0);
/// for `.range` z holds the raw range value (sensor units) and 0 marks no data (NaN).
PointCloud ReadSegCompImage(const std::filesystem::path& path);

}  // namespace facet::io
