// PLY header: magic, format, element / property declarations up to end_header.
#include <limits>
#include <unordered_set>

#include "detail/text_cursor.hpp"
#include "ply_internal.hpp"

namespace facet::io::detail {

bool PlyElement::HasLists() const {
  for (const PlyProperty& p : properties)
    if (p.is_list) return true;
  return false;
}

std::size_t PlyElement::MinRecordBytes() const {
  std::size_t bytes = 0;
  for (const PlyProperty& p : properties) bytes += ScalarSize(p.is_list ? p.count_type : p.type);
  return bytes;
}

namespace {

FaceRole RoleOf(const PlyProperty& p) {
  if (p.is_list) return (p.name == "vertex_indices" || p.name == "vertex_index") ? FaceRole::kIndices : FaceRole::kIgnore;
  if (p.name == "red" || p.name == "diffuse_red") return FaceRole::kRed;
  if (p.name == "green" || p.name == "diffuse_green") return FaceRole::kGreen;
  if (p.name == "blue" || p.name == "diffuse_blue") return FaceRole::kBlue;
  if (p.name == "alpha") return FaceRole::kAlpha;
  if (p.name == "label" || p.name == "plane_id") return FaceRole::kLabel;
  return FaceRole::kIgnore;
}

}  // namespace

PlyHeader ParsePlyHeader(std::string_view bytes, const std::string& name) {
  TextCursor cur(bytes, name);
  if (cur.AtEnd() || cur.NextLine() != "ply") throw FormatError::AtLine(name, 1, "not a PLY file (first line is not 'ply')");
  PlyHeader h;
  std::vector<std::unordered_set<std::string>> property_names;  // per element, for duplicates
  bool have_format = false;
  while (true) {
    if (cur.AtEnd()) throw FormatError::AtLine(name, cur.line(), "header ends without end_header");
    const std::vector<std::string_view> t = SplitWhitespace(cur.NextLine());
    if (t.empty()) continue;
    const std::string_view key = t[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") break;
    if (key == "format") {
      if (have_format) cur.FailLine("duplicate format line");
      if (t.size() != 3) cur.FailLine("format needs an encoding and a version");
      if (t[1] == "ascii") h.encoding = PlyEncoding::kAscii;
      else if (t[1] == "binary_little_endian") h.encoding = PlyEncoding::kBinaryLittleEndian;
      else if (t[1] == "binary_big_endian") h.encoding = PlyEncoding::kBinaryBigEndian;
      else cur.FailLine("unknown format '" + std::string(t[1].substr(0, 40)) + "'");
      have_format = true;
    } else if (key == "element") {
      std::int64_t count = 0;
      if (t.size() != 3) cur.FailLine("element needs a name and a count");
      if (!ParseInt(t[2], count) || count < 0)
        cur.FailLine("element count '" + std::string(t[2].substr(0, 40)) + "' is not a non-negative integer");
      PlyElement e;
      e.name = std::string(t[1]);
      e.count = static_cast<std::uint64_t>(count);
      e.line = cur.last_line();
      h.elements.push_back(std::move(e));
      property_names.emplace_back();
    } else if (key == "property") {
      if (h.elements.empty()) cur.FailLine("property before any element");
      PlyProperty p;
      if (t.size() == 5 && t[1] == "list") {
        p.is_list = true;
        if (!PlyScalarType(t[2], p.count_type) || IsFloat(p.count_type))
          cur.FailLine("list length type '" + std::string(t[2].substr(0, 40)) + "' is not an integer type");
        if (!PlyScalarType(t[3], p.type)) cur.FailLine("unknown property type '" + std::string(t[3].substr(0, 40)) + "'");
        p.name = std::string(t[4]);
      } else if (t.size() == 3) {
        if (!PlyScalarType(t[1], p.type)) cur.FailLine("unknown property type '" + std::string(t[1].substr(0, 40)) + "'");
        p.name = std::string(t[2]);
      } else {
        cur.FailLine("property needs 'TYPE NAME' or 'list COUNT_TYPE ITEM_TYPE NAME'");
      }
      PlyElement& e = h.elements.back();
      if (!property_names.back().insert(p.name).second) cur.FailLine("duplicate property '" + p.name.substr(0, 40) + "'");
      if (e.name == "face") {
        p.role = RoleOf(p);
        if (p.role == FaceRole::kIndices && IsFloat(p.type)) cur.FailLine("vertex indices must have an integer type");
      }
      e.properties.push_back(std::move(p));
    } else {
      cur.FailLine("unknown header line '" + std::string(key.substr(0, 40)) + "'");
    }
  }
  if (!have_format) throw FormatError::AtLine(name, cur.last_line(), "header has no format line");
  h.data_offset = cur.offset();
  h.data_line = cur.line();
  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    const PlyElement& e = h.elements[i];
    if (e.name == "vertex" && h.vertex_element < 0) {
      h.vertex_element = static_cast<int>(i);
      if (e.count > std::numeric_limits<std::uint32_t>::max())
        throw FormatError::AtLine(name, e.line, "vertex count " + std::to_string(e.count) + " exceeds 2^32-1");
    }
    if (e.name == "face" && h.face_element < 0) h.face_element = static_cast<int>(i);
  }
  return h;
}

std::vector<Column> VertexColumns(const PlyElement& vertex) {
  std::vector<Column> cols;
  std::size_t offset = 0;
  for (const PlyProperty& p : vertex.properties) {
    Column c;
    c.name = p.is_list ? std::string("_") : p.name;  // lists are skipped
    c.type = p.is_list ? p.count_type : p.type;
    c.offset = offset;
    offset += ScalarSize(c.type);
    cols.push_back(std::move(c));
  }
  return cols;
}

}  // namespace facet::io::detail
