// MeshOrganized (raw_mesh.hpp), seed 001 §2.3.
#include "facet/polygon/raw_mesh.hpp"

#include "facet/core/validate.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace facet::polygon {

void Validate(const RawMeshConfig& c) {
  RequireConfig("RawMeshConfig", c.max_edge_relative >= 0.0 && std::isfinite(c.max_edge_relative), "max_edge_relative",
                c.max_edge_relative, ">= 0");
  RequireConfig("RawMeshConfig", c.max_edge_m >= 0.0 && std::isfinite(c.max_edge_m), "max_edge_m", c.max_edge_m, ">= 0");
}

namespace {

TriangleMesh MeshWithRanges(const PointCloud& cloud, const std::vector<float>* given, const RawMeshConfig& config) {
  Validate(config);
  TriangleMesh mesh;
  mesh.vertices.frame_id = cloud.frame_id;
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> vertex_of(cloud.size(), kNone);
  std::vector<float> range(cloud.size(), 0.0f);
  const Eigen::Vector3f origin = cloud.sensor_pose.translation.cast<float>();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    vertex_of[i] = static_cast<std::uint32_t>(mesh.vertices.points.size());
    mesh.vertices.points.push_back(cloud.points[i]);
    range[i] = given != nullptr ? (*given)[i] : (cloud.points[i] - origin).norm();
  }
  mesh.vertices.width = static_cast<std::uint32_t>(mesh.vertices.points.size());
  if (!cloud.organized()) return mesh;
  const auto rel = static_cast<float>(config.max_edge_relative);
  const auto abs = static_cast<float>(config.max_edge_m);
  auto close = [&](std::size_t a, std::size_t b) {
    return (cloud.points[a] - cloud.points[b]).norm() <= abs + rel * std::min(range[a], range[b]);
  };
  auto triangle = [&](std::size_t a, std::size_t b, std::size_t c) {
    if (vertex_of[a] == kNone || vertex_of[b] == kNone || vertex_of[c] == kNone) return false;
    if (!close(a, b) || !close(b, c) || !close(c, a)) return false;
    mesh.triangles.push_back({vertex_of[a], vertex_of[b], vertex_of[c]});
    return true;
  };
  for (std::uint32_t v = 0; v + 1 < cloud.height; ++v)
    for (std::uint32_t u = 0; u + 1 < cloud.width; ++u) {
      const std::size_t p00 = cloud.Index(u, v), p10 = cloud.Index(u + 1, v);
      const std::size_t p01 = cloud.Index(u, v + 1), p11 = cloud.Index(u + 1, v + 1);
      // Counter-clockwise seen from the sensor: (p00, p01, p10) in image order (x right, y down).
      const bool all = vertex_of[p00] != kNone && vertex_of[p10] != kNone && vertex_of[p01] != kNone &&
                       vertex_of[p11] != kNone;
      const bool split_01_10 = !all || (cloud.points[p01] - cloud.points[p10]).squaredNorm() <=
                                           (cloud.points[p00] - cloud.points[p11]).squaredNorm();
      if (split_01_10 && (all || (vertex_of[p01] != kNone && vertex_of[p10] != kNone))) {
        triangle(p00, p01, p10);
        triangle(p10, p01, p11);
      } else {
        triangle(p00, p01, p11);
        triangle(p00, p11, p10);
      }
    }
  return mesh;
}

}  // namespace

TriangleMesh MeshOrganized(const PointCloud& cloud, const RawMeshConfig& config) {
  return MeshWithRanges(cloud, nullptr, config);
}

TriangleMesh MeshOrganized(const PointCloud& cloud, const std::vector<float>& range_m, const RawMeshConfig& config) {
  if (range_m.size() != cloud.size())
    throw std::invalid_argument("MeshOrganized: " + std::to_string(range_m.size()) + " ranges for " +
                                std::to_string(cloud.size()) + " points");
  return MeshWithRanges(cloud, &range_m, config);
}

}  // namespace facet::polygon
