// Point-to-model distances and ModelStatistics (model.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "facet/polygon/model.hpp"

namespace facet::polygon {
namespace {

// Uniform grid over the triangles' bounding box; each cell lists the triangles whose box meets it.
class TriangleGrid {
 public:
  explicit TriangleGrid(const TriangleMesh& mesh) : mesh_(mesh) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& t : mesh.triangles)
      for (const std::uint32_t i : t) {
        lo = lo.cwiseMin(V(i));
        hi = hi.cwiseMax(V(i));
      }
    if (mesh.triangles.empty()) return;
    cell_ = std::max((hi - lo).maxCoeff() / 32.0, 1e-9);
    lo_ = lo;
    for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>((hi[a] - lo[a]) / cell_) + 1;
    cells_.resize(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2]);
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      Eigen::Vector3d tlo = V(mesh.triangles[t][0]), thi = tlo;
      for (const std::uint32_t i : mesh.triangles[t]) {
        tlo = tlo.cwiseMin(V(i));
        thi = thi.cwiseMax(V(i));
      }
      const Eigen::Vector3i a = CellOf(tlo), b = CellOf(thi);
      for (int z = a.z(); z <= b.z(); ++z)
        for (int y = a.y(); y <= b.y(); ++y)
          for (int x = a.x(); x <= b.x(); ++x) cells_[Flat(x, y, z)].push_back(t);
    }
  }

  double Distance(const Eigen::Vector3d& p) const {
    double best = std::numeric_limits<double>::infinity();
    if (mesh_.triangles.empty()) return best;
    const Eigen::Vector3i c = CellOf(p);
    const int max_r = std::max({dims_[0], dims_[1], dims_[2]});
    for (int r = 0; r <= max_r; ++r) {
      for (int z = c.z() - r; z <= c.z() + r; ++z)
        for (int y = c.y() - r; y <= c.y() + r; ++y)
          for (int x = c.x() - r; x <= c.x() + r; ++x) {
            if (std::max({std::abs(x - c.x()), std::abs(y - c.y()), std::abs(z - c.z())}) != r) continue;
            if (x < 0 || y < 0 || z < 0 || x >= dims_[0] || y >= dims_[1] || z >= dims_[2]) continue;
            for (const std::uint32_t t : cells_[Flat(x, y, z)]) {
              const auto& tri = mesh_.triangles[t];
              best = std::min(best, PointTriangleDistance(p, V(tri[0]), V(tri[1]), V(tri[2])));
            }
          }
      if (best <= r * cell_) break;  // every unvisited cell is at least r cells away
    }
    return best;
  }

 private:
  Eigen::Vector3d V(std::uint32_t i) const { return mesh_.vertices.points[i].cast<double>(); }
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const {
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a) {
      const double f = std::floor((p[a] - lo_[a]) / cell_);
      c[a] = static_cast<int>(std::clamp(f, 0.0, static_cast<double>(dims_[a] - 1)));
    }
    return c;
  }
  std::size_t Flat(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + static_cast<std::size_t>(y)) * dims_[0] + static_cast<std::size_t>(x);
  }

  const TriangleMesh& mesh_;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  double cell_ = 1.0;
  int dims_[3] = {1, 1, 1};
  std::vector<std::vector<std::uint32_t>> cells_;
};

}  // namespace

double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  // Closest point by the Voronoi regions of the vertices, edges and face.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0)) return std::min({ap.norm(), bp.norm(), cp.norm()});  // degenerate triangle
  const double v = vb / denom, w = vc / denom;
  return (p - (a + ab * v + ac * w)).norm();
}

std::vector<double> DistancesToMesh(const std::vector<Eigen::Vector3d>& points, const TriangleMesh& mesh) {
  const TriangleGrid grid(mesh);
  std::vector<double> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = grid.Distance(points[i]);
  return out;
}

ModelStatistics ComputeModelStatistics(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                                       const std::vector<PlanarPolygon>& polygons, const TriangleMesh& mesh) {
  ModelStatistics s;
  std::set<std::uint32_t> ids;
  for (const PlanarPolygon& p : polygons) {
    ids.insert(p.plane_id);
    s.vertices += VertexCount(p.polygon);
  }
  s.regions = ids.size();
  s.polygons = polygons.size();
  s.triangles = mesh.triangles.size();
  s.input_points = cloud.CountValid();
  s.compression_rate = s.input_points == 0 ? 0.0 : 1.0 - 3.0 * static_cast<double>(s.triangles) / static_cast<double>(s.input_points);
  // Per plane: the points of that label against that plane's triangles.
  const std::uint32_t max_id = ids.empty() ? 0 : *ids.rbegin();
  std::vector<TriangleMesh> per_plane(max_id + 1);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const std::uint32_t id = t < mesh.triangle_labels.size() ? mesh.triangle_labels[t] : 0;
    if (id == 0 || id > max_id) continue;
    TriangleMesh& m = per_plane[id];
    std::array<std::uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      tri[k] = static_cast<std::uint32_t>(m.vertices.points.size());
      m.vertices.points.push_back(mesh.vertices.points[mesh.triangles[t][k]]);
    }
    m.triangles.push_back(tri);
  }
  std::vector<std::vector<Eigen::Vector3d>> points(max_id + 1);
  for (std::size_t i = 0; i < cloud.size() && i < labels.size(); ++i)
    if (labels[i] != 0 && labels[i] <= max_id && cloud.IsValid(i) && !per_plane[labels[i]].triangles.empty())
      points[labels[i]].push_back(cloud.points[i].cast<double>());
  double sum = 0.0, sum2 = 0.0;
  for (std::uint32_t id = 1; id <= max_id; ++id) {
    for (const double d : DistancesToMesh(points[id], per_plane[id])) {
      ++s.modelled_points;
      sum += d;
      sum2 += d * d;
      s.max_distance_m = std::max(s.max_distance_m, d);
    }
  }
  if (s.modelled_points > 0) {
    s.mean_distance_m = sum / static_cast<double>(s.modelled_points);
    s.rms_distance_m = std::sqrt(sum2 / static_cast<double>(s.modelled_points));
  }
  return s;
}

}  // namespace facet::polygon
