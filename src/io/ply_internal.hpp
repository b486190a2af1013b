#pragma once
// Internal to the PLY codec: the parsed header and the face assembly shared by the ascii and
// binary readers.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "facet/core/mesh.hpp"
#include "facet/io/ply.hpp"
#include "pcd_columns.hpp"

namespace facet::io::detail {

/// What a face property feeds.
enum class FaceRole : std::uint8_t { kIgnore, kIndices, kRed, kGreen, kBlue, kAlpha, kLabel };

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::kF32;  ///< scalar type, or the item type of a list
  bool is_list = false;
  ScalarType count_type = ScalarType::kU8;  ///< list length type (integer)
  FaceRole role = FaceRole::kIgnore;        ///< set for the properties of element "face"
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t line = 0;  ///< header line of the element declaration
  bool HasLists() const;
  /// Bytes of one binary record when every list is empty.
  std::size_t MinRecordBytes() const;
  /// Tokens of one ascii record when every list is empty.
  std::size_t MinRecordTokens() const { return properties.size(); }
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::kAscii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;  ///< first byte after end_header
  std::size_t data_line = 0;    ///< 1-based line of the first ascii record
  int vertex_element = -1;      ///< index into elements, or -1
  int face_element = -1;
};

/// Parses and validates the header; throws FormatError naming the header line.
PlyHeader ParsePlyHeader(std::string_view bytes, const std::string& name);

/// Vertex columns (scalar properties, point-major offsets; lists are Target::kSkip placeholders).
std::vector<Column> VertexColumns(const PlyElement& vertex);

/// One face record on its way into the mesh.
struct FaceRecord {
  std::vector<std::uint32_t> indices;
  double channel[4] = {0.0, 0.0, 0.0, 255.0};  ///< red green blue alpha, as stored
  bool float_colour = false;                   ///< channels are 0..1 floats
  double label = 0.0;
};

/// Whether the face element carries a colour (any of red, green, blue) and a label.
struct FaceChannels {
  bool colour = false, label = false;
};
FaceChannels FaceChannelsOf(const PlyElement& face);

/// Fan-triangulates the polygon (fewer than 3 indices: no triangle) and appends per-triangle
/// colour / label when the face element has them.
void AddFace(const FaceRecord& face, bool has_colour, bool has_label, TriangleMesh& mesh);

void ReadPlyBinary(const PlyHeader& h, std::string_view bytes, const std::string& name, TriangleMesh& mesh);
void ReadPlyAscii(const PlyHeader& h, std::string_view bytes, const std::string& name, TriangleMesh& mesh);

}  // namespace facet::io::detail
