// BuildModelMesh and PlaneColor (model.hpp).
#include <array>
#include <cmath>
#include <vector>

#include "detail/parallel.hpp"
#include "facet/core/validate.hpp"
#include "facet/polygon/model.hpp"
#include "facet/polygon/triangulate.hpp"

namespace facet::polygon {

std::uint32_t PlaneColor(std::uint32_t plane_id) {
  if (plane_id == 0) return 0xFF808080u;
  // Golden-ratio hue steps, full saturation, value 0.9: neighbours in id get distant hues.
  const double hue = std::fmod(static_cast<double>(plane_id) * 0.618033988749895, 1.0) * 6.0;
  const int sector = static_cast<int>(hue);
  const double f = hue - sector, v = 0.9, p = 0.15, q = v - (v - p) * f, t = p + (v - p) * f;
  double r = v, g = t, b = p;
  switch (sector) {
    case 0: r = v; g = t; b = p; break;
    case 1: r = q; g = v; b = p; break;
    case 2: r = p; g = v; b = t; break;
    case 3: r = p; g = q; b = v; break;
    case 4: r = t; g = p; b = v; break;
    default: r = v; g = p; b = q; break;
  }
  auto byte = [](double x) { return static_cast<std::uint32_t>(x * 255.0 + 0.5); };
  return 0xFF000000u | (byte(r) << 16) | (byte(g) << 8) | byte(b);
}

namespace {

struct Surface {
  std::vector<Eigen::Vector2d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// Each polygon's surface alone, one task each (a function apart, so that no lambda's name holds
// BuildModelMesh: the profiles toggle on that name).
std::vector<Surface> Surfaces(const std::vector<PlanarPolygon>& polygons, const ModelMeshConfig& config) {
  std::vector<Surface> surfaces(polygons.size());
  detail::RunWithThreads(config.threads, [&](const detail::Parallel& par) {
    detail::ForEachIndex(par, polygons.size(), [&](std::size_t i) {
      if (config.surface == SurfaceKind::kQuadtree) {
        QuadtreeSurface q = BuildQuadtreeSurface(polygons[i].polygon, config.quadtree);
        surfaces[i] = {std::move(q.vertices), std::move(q.triangles)};
      } else {
        surfaces[i] = {FlattenVertices(polygons[i].polygon), Triangulate(polygons[i].polygon).triangles};
      }
    });
  });
  return surfaces;
}

}  // namespace

TriangleMesh BuildModelMesh(const std::vector<PlanarPolygon>& polygons, const ModelMeshConfig& config) {
  RequireConfig("ModelMeshConfig", config.threads >= 0, "threads", config.threads, ">= 0");
  const std::vector<Surface> surfaces = Surfaces(polygons, config);  // appended in polygon order
  TriangleMesh mesh;
  std::size_t vertex_count = 0, triangle_count = 0;
  for (const Surface& s : surfaces) {
    vertex_count += s.vertices.size();
    triangle_count += s.triangles.size();
  }
  mesh.vertices.points.reserve(vertex_count);
  mesh.triangles.reserve(triangle_count);
  mesh.triangle_labels.reserve(triangle_count);
  mesh.triangle_rgba.reserve(triangle_count);
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const PlanarPolygon& p = polygons[i];
    const auto base = static_cast<std::uint32_t>(mesh.vertices.points.size());
    for (const Eigen::Vector2d& uv : surfaces[i].vertices)
      mesh.vertices.points.push_back(p.frame.ToWorld(uv).cast<float>());
    const std::uint32_t rgba = PlaneColor(p.plane_id);
    for (const auto& t : surfaces[i].triangles) {
      mesh.triangles.push_back({base + t[0], base + t[1], base + t[2]});
      mesh.triangle_labels.push_back(p.plane_id);
      mesh.triangle_rgba.push_back(rgba);
    }
  }
  mesh.vertices.width = static_cast<std::uint32_t>(mesh.vertices.points.size());
  mesh.vertices.height = 1;
  return mesh;
}

}  // namespace facet::polygon
