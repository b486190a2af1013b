#pragma once
/// \file PLY 1.0: ascii, binary_little_endian and binary_big_endian.
///
/// Vertex properties (any scalar type, names char..double or int8..float64) map like PCD fields:
/// x y z; nx ny nz (or normal_x..); intensity / scalar_intensity; red green blue [alpha] (or
/// diffuse_*; integer 0..255, float 0..1; alpha 255 when absent) → rgba; label → labels; ring;
/// time / t (float32; float64 times stay extras); others → extra with their type; list properties of vertices are skipped. Faces:
/// the list `vertex_indices` / `vertex_index` (any integer count and index types) is
/// fan-triangulated (polygons with fewer than 3 vertices give no triangle); red green blue
/// [alpha] → triangle_rgba and label / plane_id → triangle_labels, repeated for each triangle of
/// the polygon. Other elements are skipped. Element counts are checked against the remaining
/// bytes, list lengths against the file, indices against the vertex count (FormatError naming the
/// byte offset or ascii line).
///
/// Writers: vertex x y z, nx ny nz, intensity (float), red green blue alpha (uchar, from rgba),
/// label (uint), ring (ushort), time (float), extras with their type (an extra of count c becomes
/// name_0 .. name_{c-1}); faces as `list uchar int vertex_indices` with optional red green blue
/// (alpha only when some face is not opaque) and uint label. The cloud's rows are not kept.
#include <filesystem>
#include <string>
#include <string_view>

#include "facet/core/mesh.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::io {

enum class PlyEncoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

/// Reads a PLY file as a mesh (no faces: triangles empty). Throws IoError / FormatError.
TriangleMesh ReadPlyMesh(const std::filesystem::path& path);
TriangleMesh ParsePly(std::string_view bytes, const std::string& name);
/// Reads only the vertices.
PointCloud ReadPly(const std::filesystem::path& path);

std::string EncodePly(const TriangleMesh& mesh, PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian);
void WritePly(const std::filesystem::path& path, const TriangleMesh& mesh,
              PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian);
void WritePly(const std::filesystem::path& path, const PointCloud& cloud,
              PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian);

}  // namespace facet::io
