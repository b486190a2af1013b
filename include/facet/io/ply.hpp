#pragma once
/// \file PLY 1.0: ascii, binary_little_endian and binary_big_endian. Vertex properties map like
/// PCD fields (x y z, nx ny nz / normal_x.., intensity / scalar_intensity, red green blue [alpha],
/// label, others → extra); faces (vertex_indices / vertex_index lists) are read as triangles
/// (polygons fan-triangulated). Other elements are skipped.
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
