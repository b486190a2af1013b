#pragma once
/// \file Plain-text and simple binary point formats:
/// - XYZ / CSV: one point per line, `x y z [v...]` separated by spaces, tabs or commas; an
///   optional first header line of names (CSV), `#` comments. Extra columns become fields
///   (named by the header, or intensity for a 4th column, then col4, col5...).
/// - KITTI velodyne `.bin`: N records of 4 little-endian float32 x y z reflectance.
/// - Oakland 3-D `.xyz_label_conf` (read): `x y z label confidence`, `#` comments; label →
///   labels, confidence → extra field "confidence".
/// - MESA SR4000 SR_3D_View ASCII export (read): six `%`-headed sections (distance, x, y,
///   amplitude, confidence, time stamp), 144 rows × 176 columns (any consistent size accepted);
///   organized cloud with point = (x, y, distance), intensity = amplitude, extra "confidence".
#include <filesystem>
#include <string>
#include <string_view>

#include "facet/core/point_cloud.hpp"

namespace facet::io {

PointCloud ReadXyz(const std::filesystem::path& path);
PointCloud ParseXyz(std::string_view bytes, const std::string& name);
/// Writes x y z and every scalar field, with a `# x y z ...` header comment line; `.csv` paths
/// get commas and a plain header line.
void WriteXyz(const std::filesystem::path& path, const PointCloud& cloud);

PointCloud ReadKittiBin(const std::filesystem::path& path);
PointCloud ParseKittiBin(std::string_view bytes, const std::string& name);
/// Writes x y z and intensity (0 when the cloud has none); invalid points are skipped.
void WriteKittiBin(const std::filesystem::path& path, const PointCloud& cloud);

PointCloud ReadOakland(const std::filesystem::path& path);
PointCloud ParseOakland(std::string_view bytes, const std::string& name);

PointCloud ReadSr4000(const std::filesystem::path& path);
PointCloud ParseSr4000(std::string_view bytes, const std::string& name);

}  // namespace facet::io
