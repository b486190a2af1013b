#pragma once
/// \file Pictures of per-point labels (planes, classes) as 8-bit RGB PNG: organized clouds pixel
/// for pixel, unorganized clouds as a panorama around the sensor origin.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "facet/core/intrinsics.hpp"
#include "facet/core/mesh.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::io {

struct RgbImage {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major, 3 bytes per pixel
};

/// 8-bit RGB PNG bytes. std::invalid_argument when rgb.size() != 3·width·height or it is empty.
std::string EncodePngRgb(const RgbImage& image);

struct LabelImageConfig {
  /// Unorganized clouds: panorama size [px] (azimuth × elevation, equirectangular), both >= 8.
  std::uint32_t panorama_width = 1440;
  std::uint32_t panorama_height = 480;
  /// Elevation range of the panorama [deg], measured from the horizontal plane (the plane
  /// orthogonal to the cloud's direction of least spread, so floors and ceilings are up and down).
  double min_elevation_deg = -60.0;
  double max_elevation_deg = 60.0;
};

/// Colour of a label: black for an invalid point, grey for label 0, and for label k >= 1 a
/// saturated hue from the golden-angle sequence (neighbouring ids differ clearly). Deterministic.
std::array<std::uint8_t, 3> LabelColour(std::uint32_t label, bool valid);

/// The picture of `labels` (one per point of `cloud`). Organized clouds give width × height
/// pixels; unorganized ones a panorama in which each pixel shows its nearest point.
/// std::invalid_argument when labels.size() != cloud.size() or the config is out of range.
RgbImage RenderLabels(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                      const LabelImageConfig& config = {});

/// The picture of a model mesh through a pinhole camera at the origin of the mesh's frame (x right,
/// y down, z forward; distortion ignored): each pixel shows the colour of the nearest triangle's
/// label (LabelColour of triangle_labels, or of 1 without labels), black where no triangle is.
/// Triangles with a vertex at z <= 0 are left out. std::invalid_argument for an inconsistent mesh
/// or intrinsics without a size.
RgbImage RenderMeshLabels(const TriangleMesh& mesh, const CameraIntrinsics& camera);

/// RenderLabels, written atomically as PNG.
void WriteLabelImage(const std::filesystem::path& path, const PointCloud& cloud,
                     const std::vector<std::uint32_t>& labels, const LabelImageConfig& config = {});

}  // namespace facet::io
