// ASCII PLY payload: one record per line, values separated by whitespace.
#include "detail/text_cursor.hpp"
#include "ply_internal.hpp"

namespace facet::io::detail {
namespace {

// "'token' " (at most 40 characters of it); built by appends (GCC 12 misdiagnoses "'" + string).
std::string Quoted(std::string_view token) {
  std::string q(1, '\'');
  q.append(token.substr(0, 40));
  q.append("' ");
  return q;
}

class Records {
 public:
  Records(std::string_view bytes, const PlyHeader& h, const std::string& name)
      : cur_(bytes, name), name_(name), shift_(h.data_line - 1) {
    cur_.Skip(h.data_offset);
  }
  std::size_t remaining() const { return cur_.rest().size(); }
  std::size_t next_line() const { return cur_.line() + shift_; }
  std::size_t line() const { return cur_.last_line() + shift_; }

  /// Tokens of the next non-blank line; throws when the payload ends first.
  const std::vector<std::string_view>& Next(const PlyElement& e, std::uint64_t record) {
    while (true) {
      if (cur_.AtEnd())
        throw FormatError::AtLine(name_, next_line(),
                                  "file ends after " + std::to_string(record) + " of " + std::to_string(e.count) +
                                      " '" + e.name + "' records");
      tokens_ = SplitWhitespace(cur_.NextLine());
      if (!tokens_.empty()) return tokens_;
    }
  }
  [[noreturn]] void Fail(const std::string& message) const { throw FormatError::AtLine(name_, line(), message); }

 private:
  TextCursor cur_;
  const std::string& name_;
  std::size_t shift_;
  std::vector<std::string_view> tokens_;
};

// Walks the tokens of one record property by property.
struct TokenWalk {
  const std::vector<std::string_view>& tokens;
  const Records& records;
  std::size_t next = 0;

  std::string_view Take() {
    if (next >= tokens.size()) records.Fail("record has too few values");
    return tokens[next++];
  }
  double Number(ScalarType type, const std::string& property) {
    const std::string_view t = Take();
    double v = 0.0;
    if (!ParseScalarToken(type, t, v))
      records.Fail(Quoted(t) + "is not a valid " + PlyTypeName(type) + " for property " + property);
    return v;
  }
  std::size_t Length(const PlyProperty& p) {
    const double v = Number(p.count_type, p.name);
    if (v < 0 || v > static_cast<double>(tokens.size() - next))
      records.Fail("list length " + std::to_string(static_cast<std::int64_t>(v)) + " of " + p.name + " exceeds the " +
                   std::to_string(tokens.size() - next) + " values left on the line");
    return static_cast<std::size_t>(v);
  }
  void End() const {
    if (next != tokens.size())
      records.Fail("record has " + std::to_string(tokens.size()) + " values, expected " + std::to_string(next));
  }
};

void ReadVertices(const PlyElement& e, Records& in, PointCloud& cloud) {
  std::vector<Column> cols = VertexColumns(e);
  BindColumns(cols, Naming::kPly, e.count, cloud);
  for (std::size_t i = 0; i < e.count; ++i) {
    TokenWalk walk{in.Next(e, i), in};
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
      const PlyProperty& prop = e.properties[p];
      if (prop.is_list) {
        const std::size_t len = walk.Length(prop);
        for (std::size_t j = 0; j < len; ++j) walk.Number(prop.type, prop.name);
        continue;
      }
      const std::string_view t = walk.Take();
      if (cols[p].target == Target::kSkip) continue;
      if (!DecodeToken(cols[p], 0, i, t, cloud))
        in.Fail(Quoted(t) + "is not a valid " + PlyTypeName(prop.type) + " for property " + prop.name);
    }
    walk.End();
  }
}

void ReadFaces(const PlyElement& e, std::uint64_t vertex_count, Records& in, TriangleMesh& mesh) {
  const auto [has_colour, has_label] = FaceChannelsOf(e);
  mesh.triangles.reserve(e.count);
  FaceRecord face;
  for (std::uint64_t f = 0; f < e.count; ++f) {
    TokenWalk walk{in.Next(e, f), in};
    face.indices.clear();
    face.channel[3] = 255.0;
    for (const PlyProperty& p : e.properties) {
      if (p.is_list) {
        const std::size_t len = walk.Length(p);
        for (std::size_t j = 0; j < len; ++j) {
          const double v = walk.Number(p.type, p.name);
          if (p.role != FaceRole::kIndices) continue;
          if (v < 0 || v >= static_cast<double>(vertex_count))
            in.Fail("face " + std::to_string(f) + ": vertex index " + std::to_string(static_cast<std::int64_t>(v)) +
                    " out of range (" + std::to_string(vertex_count) + " vertices)");
          face.indices.push_back(static_cast<std::uint32_t>(v));
        }
        continue;
      }
      const double v = walk.Number(p.type, p.name);
      switch (p.role) {
        case FaceRole::kRed: face.channel[0] = v; break;
        case FaceRole::kGreen: face.channel[1] = v; break;
        case FaceRole::kBlue: face.channel[2] = v; break;
        case FaceRole::kAlpha: face.channel[3] = v; break;
        case FaceRole::kLabel: face.label = v; break;
        default: break;
      }
      if (p.role >= FaceRole::kRed && p.role <= FaceRole::kAlpha) face.float_colour = IsFloat(p.type);
    }
    walk.End();
    AddFace(face, has_colour, has_label, mesh);
  }
}

}  // namespace

void ReadPlyAscii(const PlyHeader& h, std::string_view bytes, const std::string& name, TriangleMesh& mesh) {
  Records in(bytes, h, name);
  const std::uint64_t vertex_count =
      h.vertex_element >= 0 ? h.elements[static_cast<std::size_t>(h.vertex_element)].count : 0;
  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    const PlyElement& e = h.elements[i];
    const std::size_t tokens = e.MinRecordTokens();
    if (tokens == 0) {
      if (static_cast<int>(i) == h.vertex_element && e.count > 0)
        throw FormatError::AtLine(name, e.line, "element 'vertex' has no properties");
      continue;
    }
    // Each value takes at least one character and one separator.
    if (e.count > (in.remaining() + 1) / (2 * tokens))
      throw FormatError::AtLine(name, in.next_line(),
                                "element '" + e.name + "' declares " + std::to_string(e.count) +
                                    " records, more than the " + std::to_string(in.remaining()) +
                                    " bytes left can hold");
    if (static_cast<int>(i) == h.vertex_element)
      ReadVertices(e, in, mesh.vertices);
    else if (static_cast<int>(i) == h.face_element)
      ReadFaces(e, vertex_count, in, mesh);
    else
      for (std::uint64_t r = 0; r < e.count; ++r) in.Next(e, r);
  }
}

}  // namespace facet::io::detail
