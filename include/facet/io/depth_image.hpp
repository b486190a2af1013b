#pragma once
/// \file 16-bit depth images (PNG, or baseline TIFF uncompressed / PackBits / LZW / Deflate as
/// libtiff reads them) with a JSON intrinsics sidecar.
///
/// Sidecar: `IMAGE.json` (e.g. depth_0.png.json), else the image path with its extension
/// replaced by `.json`. Keys: "fx", "fy", "cx", "cy" [px] (required), "k1" "k2" "k3" "p1" "p2"
/// (optional, 0), "depth_scale" [m per unit] (optional, 0.001), "depth_type": "z" (along the
/// optical axis, default) or "range" (radial, ToF), "width" "height" [px] (optional; when present
/// the image must have that size). A depth of 0 is "no depth" and becomes NaN. The cloud's
/// frame_id is "camera" (x right, y down, z forward).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facet/core/intrinsics.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::io {

struct DepthImageMeta {
  CameraIntrinsics intrinsics;
  double depth_scale_m = 0.001;  ///< [m] per stored unit, > 0
  bool radial = false;           ///< true: stored value is the range along the ray (ToF)
};

/// Reads the sidecar. Throws IoError / FormatError naming the file and the key.
DepthImageMeta ReadDepthSidecar(const std::filesystem::path& json_path);
/// Where the sidecar of `image_path` is expected (first existing candidate, else the first).
std::filesystem::path DepthSidecarPath(const std::filesystem::path& image_path);

/// Reads a 16-bit depth PNG or TIFF and back-projects it into an organized cloud with
/// intrinsics set. Throws IoError / FormatError (wrong bit depth, size mismatch with sidecar).
PointCloud ReadDepthImage(const std::filesystem::path& image_path);
/// The same with explicit meta (no sidecar).
PointCloud ReadDepthImage(const std::filesystem::path& image_path, const DepthImageMeta& meta);

/// Writes an organized cloud that carries intrinsics as a 16-bit depth image (PNG or TIFF by
/// extension) plus its sidecar, both atomically. Depths outside the 16-bit range become 0.
void WriteDepthImage(const std::filesystem::path& image_path, const PointCloud& cloud,
                     double depth_scale_m = 0.001);

/// Decodes PNG bytes held in memory to a 16-bit grey raster (for fuzzing and tests).
struct Raster16 {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint16_t> pixels;  ///< row-major
};
/// Throw FormatError naming `name` for a corrupt or truncated file, a raster that is not 16-bit
/// single-channel, or a declared size the bytes cannot hold (checked before allocating).
Raster16 DecodePng16(std::string_view bytes, const std::string& name);
Raster16 DecodeTiff16(std::string_view bytes, const std::string& name);
/// PNG or TIFF by the signature bytes; FormatError at byte 0 for anything else.
Raster16 DecodeDepthRaster(std::string_view bytes, const std::string& name);
/// Encoders (PNG: 16-bit grey; TIFF: 16-bit minisblack, Deflate + horizontal predictor).
/// std::invalid_argument when pixels.size() != width·height or the raster is empty.
std::string EncodePng16(const Raster16& raster);
std::string EncodeTiff16(const Raster16& raster);

/// Back-projects a raster with `meta` (intrinsics width/height 0 = take the raster's; otherwise
/// they must match, else FormatError naming `name`). Pixel (u, v) → point index v·W + u.
PointCloud DepthRasterToCloud(const Raster16& raster, const DepthImageMeta& meta, const std::string& name);

}  // namespace facet::io
