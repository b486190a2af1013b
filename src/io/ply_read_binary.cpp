// Binary PLY payload (either byte order). Every element's declared count is checked against the
// bytes left before anything is allocated; list lengths are checked before they are read.
#include "facet/core/error.hpp"
#include "ply_internal.hpp"

namespace facet::io::detail {
namespace {

// Names a record for error messages without building a string per record.
struct Where {
  const std::string& element;
  std::uint64_t record;
  std::string str() const { return element + " " + std::to_string(record); }
};

class Reader {
 public:
  Reader(std::string_view bytes, std::size_t pos, const std::string& name, bool big_endian)
      : bytes_(bytes), pos_(pos), name_(name), big_endian_(big_endian) {}

  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  void Advance(std::size_t n) { pos_ += n; }
  const char* here() const { return bytes_.data() + pos_; }
  bool big_endian() const { return big_endian_; }

  void Need(std::size_t n, const Where& what) const {
    if (n > remaining())
      throw FormatError::AtByte(name_, pos_,
                                what.str() + " needs " + std::to_string(n) + " bytes, " + std::to_string(remaining()) +
                                    " left in the file");
  }
  double Scalar(ScalarType type, const Where& what) {
    Need(ScalarSize(type), what);
    const double v = LoadAsDouble(type, here(), big_endian_);
    pos_ += ScalarSize(type);
    return v;
  }
  /// Reads a list length and checks that its items fit in the file.
  std::size_t ListLength(const PlyProperty& p, const Where& what) {
    Need(ScalarSize(p.count_type), what);
    const std::int64_t n = LoadAsInt64(p.count_type, here(), big_endian_);
    if (n < 0) Fail("negative list length " + std::to_string(n) + " in " + what.str());
    pos_ += ScalarSize(p.count_type);
    const std::uint64_t len = static_cast<std::uint64_t>(n);
    if (len > remaining() / ScalarSize(p.type))
      Fail("list of " + std::to_string(len) + " items in " + what.str() + " runs past the end of the file");
    return static_cast<std::size_t>(len);
  }
  [[noreturn]] void Fail(const std::string& message) const { throw FormatError::AtByte(name_, pos_, message); }

 private:
  std::string_view bytes_;
  std::size_t pos_;
  const std::string& name_;
  bool big_endian_;
};

void ReadVertices(const PlyElement& e, Reader& in, PointCloud& cloud) {
  std::vector<Column> cols = VertexColumns(e);
  const std::size_t n = e.count;
  BindColumns(cols, Naming::kPly, n, cloud);
  if (!e.HasLists()) {  // fixed-size records: one typed strided loop per property
    const std::size_t stride = e.MinRecordBytes();
    for (const Column& c : cols)
      if (c.target != Target::kSkip) DecodeColumn(c, 0, in.here() + c.offset, stride, n, in.big_endian(), cloud);
    in.Advance(n * stride);
    return;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
      const PlyProperty& prop = e.properties[p];
      if (prop.is_list) {
        in.Advance(in.ListLength(prop, Where{e.name, i}) * ScalarSize(prop.type));
      } else {
        const double v = in.Scalar(prop.type, Where{e.name, i});
        if (cols[p].target != Target::kSkip) StoreValue(cols[p], 0, i, v, cloud);
      }
    }
}

void ReadFaces(const PlyElement& e, std::uint64_t vertex_count, Reader& in, TriangleMesh& mesh) {
  const auto [has_colour, has_label] = FaceChannelsOf(e);
  mesh.triangles.reserve(e.count);
  FaceRecord face;
  for (std::uint64_t f = 0; f < e.count; ++f) {
    face.indices.clear();
    face.channel[3] = 255.0;
    const Where what{e.name, f};
    for (const PlyProperty& p : e.properties) {
      if (p.is_list) {
        const std::size_t len = in.ListLength(p, what);
        const std::size_t item = ScalarSize(p.type);
        if (p.role != FaceRole::kIndices) {
          in.Advance(len * item);
          continue;
        }
        for (std::size_t j = 0; j < len; ++j) {
          const std::int64_t v = LoadAsInt64(p.type, in.here(), in.big_endian());
          if (v < 0 || static_cast<std::uint64_t>(v) >= vertex_count)
            in.Fail(what.str() + ": vertex index " + std::to_string(v) + " out of range (" + std::to_string(vertex_count) +
                    " vertices)");
          face.indices.push_back(static_cast<std::uint32_t>(v));
          in.Advance(item);
        }
        continue;
      }
      const double v = in.Scalar(p.type, what);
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
    AddFace(face, has_colour, has_label, mesh);
  }
}

void SkipRecords(const PlyElement& e, Reader& in) {
  if (!e.HasLists()) {
    in.Advance(e.count * e.MinRecordBytes());  // checked by the caller
    return;
  }
  for (std::uint64_t r = 0; r < e.count; ++r)
    for (const PlyProperty& p : e.properties) {
      const Where what{e.name, r};
      if (p.is_list)
        in.Advance(in.ListLength(p, what) * ScalarSize(p.type));
      else
        in.Scalar(p.type, what);
    }
}

}  // namespace

void ReadPlyBinary(const PlyHeader& h, std::string_view bytes, const std::string& name, TriangleMesh& mesh) {
  Reader in(bytes, h.data_offset, name, h.encoding == PlyEncoding::kBinaryBigEndian);
  const std::uint64_t vertex_count =
      h.vertex_element >= 0 ? h.elements[static_cast<std::size_t>(h.vertex_element)].count : 0;
  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    const PlyElement& e = h.elements[i];
    const std::size_t min = e.MinRecordBytes();
    if (min == 0) {  // no properties: nothing stored, but vertices must exist to be indexed
      if (static_cast<int>(i) == h.vertex_element && e.count > 0) in.Fail("element 'vertex' has no properties");
      continue;
    }
    if (e.count > in.remaining() / min)
      in.Fail("element '" + e.name + "' declares " + std::to_string(e.count) + " records of at least " +
              std::to_string(min) + " bytes, only " + std::to_string(in.remaining()) + " bytes remain");
    if (static_cast<int>(i) == h.vertex_element)
      ReadVertices(e, in, mesh.vertices);
    else if (static_cast<int>(i) == h.face_element)
      ReadFaces(e, vertex_count, in, mesh);
    else
      SkipRecords(e, in);
  }
}

}  // namespace facet::io::detail
