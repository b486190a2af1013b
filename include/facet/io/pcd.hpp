#pragma once
/// \file PCD v0.7 (and the older v.5 header): DATA ascii, binary and binary_compressed (LZF),
/// organized or not, any field set, COUNT > 1, VIEWPOINT.
///
/// Field mapping on read: x y z → points (any numeric type; NaN when the file has no x y z);
/// intensity → intensity; normal_x normal_y normal_z → normals (curvature stays an extra field);
/// label (integer) → labels; rgb (4 bytes, packed 0x00RRGGBB bits; alpha becomes 255) and rgba
/// (U 4, 0xAARRGGBB) → rgba; ring (integer) → ring; time / t (F 4) → time (F 8 times stay extras, keeping their precision); everything else,
/// padding fields "_" excepted, → extra with its type and count (8-byte integers as kFloat64).
/// When a file has both a written name and an alias (rgb and rgba, t and time), the written
/// name fills the member and the alias becomes an extra field.
///
/// Writers emit the fields of PointCloud::FieldNames(): x y z F 4, intensity F 4, normal_* F 4,
/// label U 4, rgba U 4, ring U 2, time F 4, extras with their type and count (an extra whose name
/// is already taken gets "_1", "_2", ... appended); WIDTH/HEIGHT as organized; VIEWPOINT from
/// sensor_pose. Ascii uses the shortest text that reads back to the same float ("nan" for NaN);
/// the binary encodings reproduce every bit.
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
