// OBJ and polygons-JSON writers (model_io.hpp).
#include "facet/polygon/model_io.hpp"

#include <charconv>
#include <cmath>

#include "facet/io/atomic_file.hpp"

namespace facet::polygon {
namespace {

void Num(std::string& s, double x) {
  if (!std::isfinite(x)) {
    s += "null";  // never produced for valid polygons; keeps the JSON parseable
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 10);
  s.append(buf, r.ptr);
}

void Ring3(std::string& s, const PlanarPolygon& p, const Ring2& ring) {
  s += '[';
  bool first = true;
  for (const Eigen::Vector3d& q : RingToWorld(p, ring)) {
    if (!first) s += ',';
    first = false;
    s += '[';
    Num(s, q.x());
    s += ',';
    Num(s, q.y());
    s += ',';
    Num(s, q.z());
    s += ']';
  }
  s += ']';
}

}  // namespace

std::string EncodeObj(const TriangleMesh& mesh) {
  std::string s = "# facet model\n";
  const auto& pts = mesh.vertices.points;
  std::vector<std::uint32_t> colour(pts.size(), 0);
  for (std::size_t t = 0; t < mesh.triangles.size() && t < mesh.triangle_rgba.size(); ++t)
    for (const std::uint32_t i : mesh.triangles[t])
      if (i < colour.size() && colour[i] == 0) colour[i] = mesh.triangle_rgba[t];
  for (std::size_t i = 0; i < pts.size(); ++i) {
    s += "v ";
    Num(s, pts[i].x());
    s += ' ';
    Num(s, pts[i].y());
    s += ' ';
    Num(s, pts[i].z());
    if (!mesh.triangle_rgba.empty()) {
      for (const int shift : {16, 8, 0}) {
        s += ' ';
        Num(s, static_cast<double>((colour[i] >> shift) & 0xFFu) / 255.0);
      }
    }
    s += '\n';
  }
  std::uint32_t group = 0;
  bool open = false;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (t < mesh.triangle_labels.size() && (!open || mesh.triangle_labels[t] != group)) {
      group = mesh.triangle_labels[t];
      open = true;
      s += "g plane_" + std::to_string(group) + "\n";
    }
    const auto& tri = mesh.triangles[t];
    s += "f " + std::to_string(tri[0] + 1) + ' ' + std::to_string(tri[1] + 1) + ' ' + std::to_string(tri[2] + 1) + '\n';
  }
  return s;
}

void WriteObj(const std::filesystem::path& path, const TriangleMesh& mesh) {
  mesh.CheckConsistent();
  io::WriteFileAtomically(path, EncodeObj(mesh));
}

std::string EncodePolygonsJson(const std::vector<PlanarPolygon>& polygons) {
  std::string s = "{\"polygons\":[";
  for (std::size_t k = 0; k < polygons.size(); ++k) {
    const PlanarPolygon& p = polygons[k];
    if (k > 0) s += ',';
    s += "{\"plane_id\":" + std::to_string(p.plane_id) + ",\"normal\":[";
    Num(s, p.plane.normal.x());
    s += ',';
    Num(s, p.plane.normal.y());
    s += ',';
    Num(s, p.plane.normal.z());
    s += "],\"d\":";
    Num(s, p.plane.d);
    s += ",\"outer\":";
    Ring3(s, p, p.polygon.outer);
    s += ",\"holes\":[";
    for (std::size_t h = 0; h < p.polygon.holes.size(); ++h) {
      if (h > 0) s += ',';
      Ring3(s, p, p.polygon.holes[h]);
    }
    s += "],\"area_m2\":";
    Num(s, Area(p.polygon));
    s += '}';
  }
  s += "]}\n";
  return s;
}

void WritePolygonsJson(const std::filesystem::path& path, const std::vector<PlanarPolygon>& polygons) {
  io::WriteFileAtomically(path, EncodePolygonsJson(polygons));
}

}  // namespace facet::polygon
