// PLY writers: every vertex field of the cloud, faces with optional colour and label.
#include <stdexcept>

#include "facet/io/atomic_file.hpp"
#include "facet/io/ply.hpp"
#include "pcd_scalar.hpp"
#include "ply_internal.hpp"

namespace facet::io {
namespace {

using detail::Column;
using detail::ScalarType;
using detail::Target;

// One PLY property per column element (an extra of count c becomes name_0 .. name_{c-1}).
struct Property {
  std::string name;
  const Column* column;
  std::uint32_t k;
  std::size_t offset;
};

std::vector<Column> VertexColumns(const PointCloud& cloud) {
  std::vector<Column> cols;
  const auto add = [&cols](const char* name, ScalarType type, Target target) { AddOutputColumn(cols, name, type, target); };
  add("x", ScalarType::kF32, Target::kX);
  add("y", ScalarType::kF32, Target::kY);
  add("z", ScalarType::kF32, Target::kZ);
  if (cloud.HasNormals()) {
    add("nx", ScalarType::kF32, Target::kNormalX);
    add("ny", ScalarType::kF32, Target::kNormalY);
    add("nz", ScalarType::kF32, Target::kNormalZ);
  }
  if (cloud.HasIntensity()) add("intensity", ScalarType::kF32, Target::kIntensity);
  if (cloud.HasRgba()) {
    add("red", ScalarType::kU8, Target::kRed);
    add("green", ScalarType::kU8, Target::kGreen);
    add("blue", ScalarType::kU8, Target::kBlue);
    add("alpha", ScalarType::kU8, Target::kAlpha);
  }
  if (cloud.HasLabels()) add("label", ScalarType::kU32, Target::kLabel);
  if (cloud.HasRing()) add("ring", ScalarType::kU16, Target::kRing);
  if (cloud.HasTime()) add("time", ScalarType::kF32, Target::kTime);
  for (std::size_t e = 0; e < cloud.extra.size(); ++e) {
    const ExtraField& f = cloud.extra[e];
    if (f.name.empty() || f.name.find_first_of(" \t\r\n") != std::string::npos)
      throw std::invalid_argument("EncodePly: extra field name '" + f.name + "' is empty or has whitespace");
    Column c;
    c.name = f.name;
    c.type = detail::FromFieldType(f.type);
    c.count = f.count;
    c.target = Target::kExtra;
    c.extra_index = e;
    cols.push_back(std::move(c));
  }
  return cols;
}

std::vector<Property> Properties(const std::vector<Column>& cols, std::size_t& record_size) {
  std::vector<Property> props;
  record_size = 0;
  for (const Column& c : cols)
    for (std::uint32_t k = 0; k < c.count; ++k) {
      props.push_back({c.count == 1 ? c.name : c.name + "_" + std::to_string(k), &c, k, record_size});
      record_size += detail::ScalarSize(c.type);
    }
  std::vector<std::string> names;
  for (const Property& p : props) names.push_back(p.name);
  detail::MakeNamesUnique(names);
  for (std::size_t i = 0; i < props.size(); ++i) props[i].name = names[i];
  return props;
}

bool NeedsAlpha(const TriangleMesh& mesh) {
  for (std::uint32_t c : mesh.triangle_rgba)
    if ((c >> 24) != 0xFFu) return true;
  return false;
}

template <bool kSwap>
void AppendBinaryFace(std::string& out, const TriangleMesh& mesh, std::size_t t, bool alpha) {
  char buf[32];
  std::size_t n = 0;
  buf[n++] = 3;
  for (std::uint32_t v : mesh.triangles[t]) {
    detail::StoreScalar<std::int32_t, kSwap>(buf + n, static_cast<std::int32_t>(v));
    n += 4;
  }
  if (!mesh.triangle_rgba.empty()) {
    const std::uint32_t c = mesh.triangle_rgba[t];
    buf[n++] = static_cast<char>((c >> 16) & 0xFF);
    buf[n++] = static_cast<char>((c >> 8) & 0xFF);
    buf[n++] = static_cast<char>(c & 0xFF);
    if (alpha) buf[n++] = static_cast<char>(c >> 24);
  }
  if (!mesh.triangle_labels.empty()) {
    detail::StoreScalar<std::uint32_t, kSwap>(buf + n, mesh.triangle_labels[t]);
    n += 4;
  }
  out.append(buf, n);
}

// Vertices from `cloud`, faces from `mesh` (whose vertices are not looked at).
std::string Encode(const PointCloud& cloud, const TriangleMesh& mesh, PlyEncoding encoding) {
  const std::vector<Column> cols = VertexColumns(cloud);
  std::size_t record = 0;
  const std::vector<Property> props = Properties(cols, record);
  const bool alpha = NeedsAlpha(mesh);
  std::string out = "ply\nformat ";
  out += encoding == PlyEncoding::kAscii                ? "ascii"
         : encoding == PlyEncoding::kBinaryLittleEndian ? "binary_little_endian"
                                                        : "binary_big_endian";
  out += " 1.0\ncomment written by Facet\nelement vertex " + std::to_string(cloud.size()) + "\n";
  for (const Property& p : props) out += std::string("property ") + detail::PlyTypeName(p.column->type) + " " + p.name + "\n";
  if (!mesh.triangles.empty()) {
    out += "element face " + std::to_string(mesh.triangles.size()) + "\nproperty list uchar int vertex_indices\n";
    if (!mesh.triangle_rgba.empty())
      out += alpha ? "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
                   : "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if (!mesh.triangle_labels.empty()) out += "property uint label\n";
  }
  out += "end_header\n";

  const std::size_t n = cloud.size();
  if (encoding == PlyEncoding::kAscii) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t p = 0; p < props.size(); ++p) {
        if (p > 0) out += ' ';
        detail::EncodeToken(*props[p].column, props[p].k, i, cloud, out);
      }
      out += '\n';
    }
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      out += "3 " + std::to_string(tri[0]) + " " + std::to_string(tri[1]) + " " + std::to_string(tri[2]);
      if (!mesh.triangle_rgba.empty()) {
        const std::uint32_t c = mesh.triangle_rgba[t];
        out += " " + std::to_string((c >> 16) & 0xFF) + " " + std::to_string((c >> 8) & 0xFF) + " " +
               std::to_string(c & 0xFF);
        if (alpha) out += " " + std::to_string(c >> 24);
      }
      if (!mesh.triangle_labels.empty()) out += " " + std::to_string(mesh.triangle_labels[t]);
      out += '\n';
    }
    return out;
  }
  const bool swap = encoding == PlyEncoding::kBinaryBigEndian;
  const std::size_t start = out.size();
  out.resize(start + n * record);
  for (const Property& p : props)
    detail::EncodeColumn(*p.column, p.k, cloud, out.data() + start + p.offset, record, swap);
  out.reserve(out.size() + mesh.triangles.size() * 21);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (swap)
      AppendBinaryFace<true>(out, mesh, t, alpha);
    else
      AppendBinaryFace<false>(out, mesh, t, alpha);
  }
  return out;
}

}  // namespace

std::string EncodePly(const TriangleMesh& mesh, PlyEncoding encoding) {
  mesh.CheckConsistent();
  return Encode(mesh.vertices, mesh, encoding);
}

void WritePly(const std::filesystem::path& path, const TriangleMesh& mesh, PlyEncoding encoding) {
  WriteFileAtomically(path, EncodePly(mesh, encoding));
}

void WritePly(const std::filesystem::path& path, const PointCloud& cloud, PlyEncoding encoding) {
  cloud.CheckConsistent();
  WriteFileAtomically(path, Encode(cloud, TriangleMesh{}, encoding));
}

}  // namespace facet::io
