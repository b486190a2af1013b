#pragma once
/// \file Plain-text and simple binary point formats:
/// - XYZ / CSV: one point per line, `x y z [v...]` separated by spaces, tabs or commas; an
///   optional first header line of names (CSV), `#` comments. Extra columns become fields
///   (named by the header, or intensity for a 4th column, then col4, col5...). Header names
///   intensity, normal_x/y/z, label, rgba, ring, time map to the cloud's members (case-insensitive,
///   x y z may be in any column); other columns become kFloat64 extra fields. A `# x y z ...`
///   comment before the data (what WriteXyz emits) names the columns the same way.
/// - KITTI velodyne `.bin`: N records of 4 little-endian float32 x y z reflectance.
/// - Oakland 3-D `.xyz_label_conf` (read): `x y z label confidence`, `#` comments; label →
///   labels, confidence → extra field "confidence".
/// - MESA SR4000 SR_3D_View ASCII export (read): six `%`-headed sections (distance, x, y,
///   amplitude, confidence, time stamp), 144 rows × 176 columns (any consistent size accepted);
///   organized cloud with point = (x, y, distance), intensity = amplitude, extra "confidence".
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "facet/core/point_cloud.hpp"

namespace facet::io {

PointCloud ReadXyz(const std::filesystem::path& path);
PointCloud ParseXyz(std::string_view bytes, const std::string& name);
/// Writes x y z and every scalar field, with a `# x y z ...` header comment line; `.csv` paths
/// get commas and a plain header line. Every point is written (invalid ones as `nan`), each
/// value as the shortest text that reads back to the same float / double; extra fields with
/// count > 1 are left out. Reading gives an unorganized cloud.
void WriteXyz(const std::filesystem::path& path, const PointCloud& cloud);

PointCloud ReadKittiBin(const std::filesystem::path& path);
PointCloud ParseKittiBin(std::string_view bytes, const std::string& name);
/// Writes x y z and intensity (0 when the cloud has none); invalid points are skipped.
void WriteKittiBin(const std::filesystem::path& path, const PointCloud& cloud);

/// An organized scan stored in KITTI records column by column (RELLIS-3D Ouster OS1 files):
/// record i = col·rings + ring. Returns a (N/rings)-wide, `rings`-high organized cloud, row =
/// ring, column = col, with ring set; records (0,0,0) are no returns (NaN), their intensity kept.
/// Throws std::invalid_argument for rings outside 1..65535, FormatError when the record count
/// is zero or not a multiple of rings.
PointCloud ReadKittiBinOrganized(const std::filesystem::path& path, std::uint32_t rings);
PointCloud ParseKittiBinOrganized(std::string_view bytes, const std::string& name, std::uint32_t rings);

PointCloud ReadOakland(const std::filesystem::path& path);
PointCloud ParseOakland(std::string_view bytes, const std::string& name);

/// Points whose distance is <= 0 or not finite (or whose x, y are not finite) are invalid (NaN);
/// intensity and confidence are kept for every pixel. Width = values in the first data row,
/// height = rows of the first section; every section must match (FormatError with the line).
PointCloud ReadSr4000(const std::filesystem::path& path);
PointCloud ParseSr4000(std::string_view bytes, const std::string& name);

/// The same plus the frame's time stamp (first value of the last section).
struct Sr4000Frame {
  double timestamp_ms = 0.0;  ///< [ms] camera time stamp, NaN when the file gives none
  PointCloud cloud;
};
Sr4000Frame ReadSr4000Frame(const std::filesystem::path& path);
Sr4000Frame ParseSr4000Frame(std::string_view bytes, const std::string& name);

}  // namespace facet::io
