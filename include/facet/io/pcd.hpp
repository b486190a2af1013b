#pragma once
/// \file PCD v0.7 (and the older v.5 header): DATA ascii, binary and binary_compressed (LZF),
/// organized or not, any field set, COUNT > 1, VIEWPOINT.
///
/// Field mapping on read: x y z → points; intensity → intensity; normal_x normal_y normal_z →
/// normals (curvature stays an extra field); label → labels; rgb (F, packed 0x00RRGGBB bits) and
/// rgba (U) → rgba; ring → ring; time / t → time; everything else, padding fields "_" excepted,
/// → extra with its type and count. Writers emit the fields of PointCloud::FieldNames().
#include <filesystem>
#include <string>
#include <string_view>

#include "facet/core/point_cloud.hpp"

namespace facet::io {

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };

/// Reads a PCD file. Throws IoError (cannot read) or FormatError naming the file and the header
/// line or byte offset of the problem. Never allocates more than the file size can justify.
PointCloud ReadPcd(const std::filesystem::path& path);
/// Parses PCD bytes already in memory; `name` is used in error messages.
PointCloud ParsePcd(std::string_view bytes, const std::string& name);

/// Encodes a cloud as PCD bytes.
std::string EncodePcd(const PointCloud& cloud, PcdEncoding encoding = PcdEncoding::kBinaryCompressed);
/// Writes a PCD file atomically.
void WritePcd(const std::filesystem::path& path, const PointCloud& cloud,
              PcdEncoding encoding = PcdEncoding::kBinaryCompressed);

}  // namespace facet::io
