// PLY entry points and the face assembly shared by the ascii and binary readers.
#include <cmath>

#include "facet/io/atomic_file.hpp"
#include "facet/io/ply.hpp"
#include "pcd_scalar.hpp"
#include "ply_internal.hpp"

namespace facet::io {

namespace detail {

FaceChannels FaceChannelsOf(const PlyElement& face) {
  FaceChannels c;
  for (const PlyProperty& p : face.properties) {
    c.colour |= p.role == FaceRole::kRed || p.role == FaceRole::kGreen || p.role == FaceRole::kBlue;
    c.label |= p.role == FaceRole::kLabel;
  }
  return c;
}

void AddFace(const FaceRecord& face, bool has_colour, bool has_label, TriangleMesh& mesh) {
  if (face.indices.size() < 3) return;  // points and edges carry no area
  std::uint32_t rgba = 0;
  if (has_colour) {
    const int shifts[4] = {16, 8, 0, 24};
    for (int c = 0; c < 4; ++c) {
      const double v = face.float_colour ? std::round(face.channel[c] * 255.0) : face.channel[c];
      rgba |= static_cast<std::uint32_t>(SaturateCast<std::uint8_t>(v)) << shifts[c];
    }
  }
  // Integer labels keep their bits (a stored -1 becomes 0xFFFFFFFF), like vertex labels.
  const auto label = static_cast<std::uint32_t>(SaturateCast<std::int64_t>(face.label));
  for (std::size_t j = 1; j + 1 < face.indices.size(); ++j) {
    mesh.triangles.push_back({face.indices[0], face.indices[j], face.indices[j + 1]});
    if (has_colour) mesh.triangle_rgba.push_back(rgba);
    if (has_label) mesh.triangle_labels.push_back(label);
  }
}

}  // namespace detail

TriangleMesh ParsePly(std::string_view bytes, const std::string& name) {
  const detail::PlyHeader h = detail::ParsePlyHeader(bytes, name);
  TriangleMesh mesh;
  if (h.encoding == PlyEncoding::kAscii)
    detail::ReadPlyAscii(h, bytes, name, mesh);
  else
    detail::ReadPlyBinary(h, bytes, name, mesh);
  mesh.vertices.width = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.height = 1;
  return mesh;
}

TriangleMesh ReadPlyMesh(const std::filesystem::path& path) { return ParsePly(ReadWholeFile(path), path.string()); }

PointCloud ReadPly(const std::filesystem::path& path) { return ReadPlyMesh(path).vertices; }

}  // namespace facet::io
