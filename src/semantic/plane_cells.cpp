#include "plane_cells.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "facet/polygon/outline.hpp"

namespace facet::semantic::detail {

CellRaster RasterizeOutline(const std::vector<Eigen::Vector2d>& points, double cell, double rms_m,
                            std::size_t max_cells) {
  CellRaster r;
  r.cell = cell;
  if (points.size() < 3) return r;
  const polygon::PointSetOutline outline = polygon::OutlinePointSet(points, {}, rms_m);
  if (outline.status != polygon::OutlineStatus::kOk || outline.polygons.empty()) return r;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const polygon::Polygon2& p : outline.polygons)
    for (const Eigen::Vector2d& v : p.outer) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  r.first_i = static_cast<long>(std::floor(lo.x() / cell));
  r.first_j = static_cast<long>(std::floor(lo.y() / cell));
  const double columns = std::floor(hi.x() / cell) - static_cast<double>(r.first_i) + 1.0;
  const double rows = std::floor(hi.y() / cell) - static_cast<double>(r.first_j) + 1.0;
  if (!(columns * rows <= static_cast<double>(max_cells))) {
    r.too_large = true;
    return r;
  }
  r.columns = static_cast<long>(columns);
  r.rows = static_cast<long>(rows);
  r.occupied.assign(static_cast<std::size_t>(r.columns * r.rows), 0);
  for (const polygon::Polygon2& p : outline.polygons) {
    Eigen::Vector2d plo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), phi = -plo;
    for (const Eigen::Vector2d& v : p.outer) {
      plo = plo.cwiseMin(v);
      phi = phi.cwiseMax(v);
    }
    const long c0 = static_cast<long>(std::floor(plo.x() / cell)) - r.first_i;
    const long c1 = static_cast<long>(std::floor(phi.x() / cell)) - r.first_i;
    const long r0 = static_cast<long>(std::floor(plo.y() / cell)) - r.first_j;
    const long r1 = static_cast<long>(std::floor(phi.y() / cell)) - r.first_j;
    for (long j = std::max(0L, r0); j <= std::min(r.rows - 1, r1); ++j)
      for (long i = std::max(0L, c0); i <= std::min(r.columns - 1, c1); ++i) {
        const Eigen::Vector2d centre((static_cast<double>(r.first_i + i) + 0.5) * cell,
                                     (static_cast<double>(r.first_j + j) + 0.5) * cell);
        if (polygon::PointInPolygon(p, centre)) r.occupied[static_cast<std::size_t>(j * r.columns + i)] = 1;
      }
  }
  return r;
}

}  // namespace facet::semantic::detail
