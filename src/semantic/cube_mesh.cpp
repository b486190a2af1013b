#include "facet/semantic/cube_mesh.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "facet/core/validate.hpp"
#include "plane_cells.hpp"

namespace facet::semantic {

void Validate(const CubeMeshConfig& c) {
  RequireConfig("CubeMeshConfig", c.cube_m > 0 && std::isfinite(c.cube_m), "cube_m", c.cube_m, "> 0");
  RequireConfig("CubeMeshConfig", c.max_distance_m > 0, "max_distance_m", c.max_distance_m, "> 0");
  RequireConfig("CubeMeshConfig", c.max_cells >= 1, "max_cells", static_cast<double>(c.max_cells), ">= 1");
}

std::string ToString(CubeMeshStatus s) {
  switch (s) {
    case CubeMeshStatus::kOk: return "ok";
    case CubeMeshStatus::kEmpty: return "empty";
    case CubeMeshStatus::kTooLarge: return "too_large";
  }
  return "unknown";
}

namespace {

// A cube's integer coordinates packed into one key (21 bits each, offset so negatives fit).
std::uint64_t CubeKey(const Eigen::Vector3d& p, double cube) {
  std::uint64_t key = 0;
  for (int k = 0; k < 3; ++k) {
    const auto i = static_cast<std::int64_t>(std::floor(p[k] / cube)) + (1 << 20);
    key = (key << 21) | (static_cast<std::uint64_t>(i) & 0x1FFFFFu);
  }
  return key;
}

// Appends the quads of one plane; returns false when its outline needed too many cells.
bool MeshPlane(const ModelPlane& plane, const std::vector<Eigen::Vector3d>& points, std::uint32_t label,
               const CubeMeshConfig& config, TriangleMesh& mesh, std::unordered_set<std::uint64_t>& cubes,
               std::size_t& quads) {
  const Eigen::Vector3d& n = plane.plane.normal;
  int a = 0;
  n.cwiseAbs().maxCoeff(&a);
  const int b = (a + 1) % 3, c = (a + 2) % 3;  // e_b × e_c = e_a
  std::vector<Eigen::Vector2d> uv;
  double sum_sq = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const double dist = plane.plane.SignedDistance(p);
    if (!(std::abs(dist) <= config.max_distance_m)) continue;
    uv.emplace_back(p[b], p[c]);
    sum_sq += dist * dist;
  }
  if (uv.size() < 3) return true;
  const detail::CellRaster raster = detail::RasterizeOutline(
      uv, config.cube_m, std::sqrt(sum_sq / static_cast<double>(uv.size())), config.max_cells);
  if (raster.too_large) return false;
  const double cube = config.cube_m;
  const auto lift = [&](long gi, long gj) {  // grid corner → point of the plane along axis a
    Eigen::Vector3d q;
    q[b] = static_cast<double>(gi) * cube;
    q[c] = static_cast<double>(gj) * cube;
    q[a] = -(plane.plane.d + n[b] * q[b] + n[c] * q[c]) / n[a];
    return q;
  };
  std::vector<std::int64_t> corner(static_cast<std::size_t>((raster.columns + 1) * (raster.rows + 1)), -1);
  const auto vertex = [&](long i, long j) {
    std::int64_t& v = corner[static_cast<std::size_t>(j * (raster.columns + 1) + i)];
    if (v < 0) {
      v = static_cast<std::int64_t>(mesh.vertices.points.size());
      mesh.vertices.points.push_back(lift(raster.first_i + i, raster.first_j + j).cast<float>());
    }
    return static_cast<std::uint32_t>(v);
  };
  const bool flip = n[a] < 0;  // counter-clockwise seen from the normal's side
  for (long j = 0; j < raster.rows; ++j)
    for (long i = 0; i < raster.columns; ++i) {
      if (!raster.At(i, j)) continue;
      const std::uint32_t v0 = vertex(i, j), v1 = vertex(i + 1, j), v2 = vertex(i + 1, j + 1), v3 = vertex(i, j + 1);
      if (flip) {
        mesh.triangles.push_back({v0, v2, v1});
        mesh.triangles.push_back({v0, v3, v2});
      } else {
        mesh.triangles.push_back({v0, v1, v2});
        mesh.triangles.push_back({v0, v2, v3});
      }
      mesh.triangle_labels.insert(mesh.triangle_labels.end(), 2, label);
      ++quads;
      const Eigen::Vector3d centre = 0.5 * (lift(raster.first_i + i, raster.first_j + j) +
                                            lift(raster.first_i + i + 1, raster.first_j + j + 1));
      cubes.insert(CubeKey(centre, cube));
    }
  return true;
}

}  // namespace

CubeMeshResult BuildCubeMesh(const std::vector<ModelPlane>& planes,
                             const std::vector<std::vector<Eigen::Vector3d>>& points, std::size_t wildcard_id,
                             const CubeMeshConfig& config) {
  Validate(config);
  if (points.size() != planes.size())
    throw std::invalid_argument("BuildCubeMesh: " + std::to_string(points.size()) + " point sets for " +
                                std::to_string(planes.size()) + " planes");
  CubeMeshResult r;
  std::unordered_set<std::uint64_t> cubes;
  bool too_large = false;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    if (!config.include_wildcard && planes[k].label == wildcard_id) continue;
    if (!planes[k].plane.normal.allFinite() || !std::isfinite(planes[k].plane.d)) continue;
    too_large |= !MeshPlane(planes[k], points[k], static_cast<std::uint32_t>(k + 1), config, r.mesh, cubes, r.quads);
  }
  r.mesh.vertices.width = static_cast<std::uint32_t>(r.mesh.vertices.points.size());
  r.mesh.vertices.height = 1;
  r.cubes = cubes.size();
  r.status = too_large ? CubeMeshStatus::kTooLarge : r.quads == 0 ? CubeMeshStatus::kEmpty : CubeMeshStatus::kOk;
  return r;
}

std::vector<std::vector<Eigen::Vector3d>> ModelPlanePoints(const ObservedScene& scene,
                                                           const std::vector<ModelPlane>& planes,
                                                           const Eigen::Matrix3d& rotation) {
  std::vector<std::vector<Eigen::Vector3d>> out(planes.size());
  for (std::size_t m = 0; m < planes.size(); ++m)
    for (const std::size_t k : planes[m].members) {
      if (k >= scene.points.size())
        throw std::invalid_argument("ModelPlanePoints: member " + std::to_string(k) + " of plane " +
                                    std::to_string(m) + " is not in the scene");
      for (const Eigen::Vector3d& p : scene.points[k]) out[m].push_back(rotation * p);
    }
  return out;
}

double MeshArea(const TriangleMesh& mesh, std::uint32_t plane_label) {
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (plane_label != 0 && (t >= mesh.triangle_labels.size() || mesh.triangle_labels[t] != plane_label)) continue;
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d p0 = mesh.vertices.points[tri[0]].cast<double>();
    const Eigen::Vector3d p1 = mesh.vertices.points[tri[1]].cast<double>();
    const Eigen::Vector3d p2 = mesh.vertices.points[tri[2]].cast<double>();
    area += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return area;
}

}  // namespace facet::semantic
