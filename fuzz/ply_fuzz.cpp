// libFuzzer target: PLY parser (ascii and both binary byte orders, faces, skipped elements).
// Whatever parses must be a consistent mesh that encodes and parses again; only FormatError may
// come out of the parser.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facet/core/error.hpp"
#include "facet/io/ply.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  facet::TriangleMesh mesh;
  try {
    mesh = facet::io::ParsePly(bytes, "fuzz.ply");
  } catch (const facet::FormatError&) {
    return 0;
  }
  mesh.CheckConsistent();  // throws std::invalid_argument (a bug) when the reader built a bad mesh
  if (mesh.vertices.size() <= 4096 && mesh.triangles.size() <= 4096) {
    const facet::TriangleMesh again = facet::io::ParsePly(facet::io::EncodePly(mesh), "again.ply");
    if (again.vertices.size() != mesh.vertices.size() || again.triangles != mesh.triangles) __builtin_trap();
  }
  return 0;
}
