// Concave outline of a 2D point set through an occupancy grid (outline.hpp, OutlinePointSet).
#include <algorithm>
#include <cmath>

#include "detail/label_contours.hpp"
#include "detail/outline_internal.hpp"

namespace facet::polygon {
namespace {

using detail::GridShape;

std::vector<std::uint32_t> Occupancy(const std::vector<Eigen::Vector2d>& pts, const GridShape& g, std::size_t& occupied) {
  std::vector<std::uint32_t> grid(static_cast<std::size_t>(g.width) * g.height, 0);
  occupied = 0;
  for (const Eigen::Vector2d& p : pts) {
    const auto u = static_cast<std::size_t>((p.x() - g.min.x()) / g.cell);
    const auto v = static_cast<std::size_t>((p.y() - g.min.y()) / g.cell);
    std::uint32_t& c = grid[std::min<std::size_t>(v, g.height - 1) * g.width + std::min<std::size_t>(u, g.width - 1)];
    occupied += c == 0 ? 1 : 0;
    c = 1;
  }
  return grid;
}

// One morphological closing with a 3×3 element (dilate, then erode); the border stays empty.
void Close(std::vector<std::uint32_t>& grid, std::uint32_t w, std::uint32_t h) {
  auto pass = [&](bool dilate) {
    std::vector<std::uint32_t> out(grid.size(), 0);
    for (std::uint32_t v = 1; v + 1 < h; ++v)
      for (std::uint32_t u = 1; u + 1 < w; ++u) {
        const std::uint32_t wanted = dilate ? 1 : 0;
        bool any = false;
        for (std::uint32_t vv = v - 1; vv <= v + 1 && !any; ++vv)
          for (std::uint32_t uu = u - 1; uu <= u + 1 && !any; ++uu) any = grid[vv * w + uu] == wanted;
        out[v * w + u] = dilate ? (any ? 1 : 0) : (any ? 0 : 1);
      }
    grid = std::move(out);
  };
  pass(true);
  pass(false);
}

}  // namespace

namespace detail {

bool FitGrid(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double cell, std::size_t max_cells, GridShape& g) {
  for (int grow = 0; grow < 64; ++grow, cell *= 1.25) {
    const double w = std::ceil((hi.x() - lo.x()) / cell) + 1.0 + 2.0 * kGridMargin;
    const double h = std::ceil((hi.y() - lo.y()) / cell) + 1.0 + 2.0 * kGridMargin;
    if (!std::isfinite(w) || !std::isfinite(h)) return false;
    if (w * h <= static_cast<double>(max_cells)) {
      g.cell = cell;
      g.width = static_cast<std::uint32_t>(w);
      g.height = static_cast<std::uint32_t>(h);
      g.min = lo - Eigen::Vector2d::Constant(static_cast<double>(kGridMargin) * cell);
      return true;
    }
  }
  return false;
}

std::vector<RawPolygon> TraceOccupancy(const std::vector<std::uint32_t>& grid, std::uint32_t width,
                                       std::uint32_t height, const Eigen::Vector2d& min, double cell) {
  // Trace the occupied cells like a label grid; cell centres map affinely to the plane.
  const std::vector<ContourRing> rings = TraceLabelContours(grid, width, height);
  std::vector<RawPolygon> raw;
  std::vector<const ContourRing*> holes;
  std::vector<Ring2> outer_cells;
  auto to_plane = [&](const Eigen::Vector2d& c) { return Eigen::Vector2d(min + (c + Eigen::Vector2d::Constant(0.5)) * cell); };
  for (const ContourRing& ring : rings) {
    if (ring.signed_area_px < 0.0) {
      holes.push_back(&ring);
      continue;
    }
    Ring2 cells, plane;
    for (const ContourVertex& v : RemoveCollinearVertices(ring.vertices, width)) {
      cells.push_back(ImagePosition(v, width));
      plane.push_back(to_plane(cells.back()));
    }
    raw.push_back({Polygon2{std::move(plane), {}}, cell});
    outer_cells.push_back(std::move(cells));
  }
  for (const ContourRing* hole : holes) {
    const Eigen::Vector2d probe = ImagePosition(hole->vertices[0], width);
    std::size_t best = raw.size();
    double best_area = std::numeric_limits<double>::infinity();
    for (std::size_t o = 0; o < raw.size(); ++o) {
      const double a = std::abs(SignedArea(outer_cells[o]));
      if (a < best_area && PointInRing(outer_cells[o], probe)) {
        best = o;
        best_area = a;
      }
    }
    if (best == raw.size()) continue;
    Ring2 plane;
    for (const ContourVertex& v : RemoveCollinearVertices(hole->vertices, width))
      plane.push_back(to_plane(ImagePosition(v, width)));
    raw[best].polygon.holes.push_back(std::move(plane));
  }
  std::vector<RawPolygon> valid;
  for (RawPolygon& r : raw)
    if (IsValid(r.polygon)) valid.push_back(std::move(r));
  return valid;
}

}  // namespace detail

PointSetOutline OutlinePointSet(const std::vector<Eigen::Vector2d>& points, const OutlineConfig& config, double rms_m) {
  Validate(config);
  PointSetOutline out;
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(points.size());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Eigen::Vector2d& p : points)
    if (std::isfinite(p.x()) && std::isfinite(p.y())) {
      pts.push_back(p);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  if (pts.size() < 3 || lo == hi) {
    out.status = OutlineStatus::kTooFewPoints;
    return out;
  }
  // Collinear: the smallest eigenvalue of the 2D covariance vanishes against the largest.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : pts) cov += (p - mean) * (p - mean).transpose();
  const double tr = cov.trace(), det = cov.determinant();
  if (!std::isfinite(tr) || !std::isfinite(det)) {
    out.status = OutlineStatus::kCollinear;
    return out;
  }
  const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  const double l_min = 0.5 * tr - disc, l_max = 0.5 * tr + disc;
  if (!(l_min > 1e-12 * l_max)) {
    out.status = OutlineStatus::kCollinear;
    return out;
  }
  GridShape g;
  double cell = config.grid_cell_m;
  if (cell <= 0.0) {
    // Mean spacing from the occupied area at a first cell of √(bbox area / n).
    const double c0 = std::sqrt((hi.x() - lo.x()) * (hi.y() - lo.y()) / static_cast<double>(pts.size()));
    std::size_t occupied = 0;
    if (!(c0 > 0.0) || !detail::FitGrid(lo, hi, c0, config.max_grid_cells, g)) {
      out.status = OutlineStatus::kCollinear;
      return out;
    }
    Occupancy(pts, g, occupied);
    const double spacing = std::sqrt(static_cast<double>(occupied) * g.cell * g.cell / static_cast<double>(pts.size()));
    cell = config.grid_cell_factor * spacing;
  }
  if (!(cell > 0.0) || !detail::FitGrid(lo, hi, cell, config.max_grid_cells, g)) {
    out.status = OutlineStatus::kCollinear;
    return out;
  }
  out.cell_m = g.cell;
  std::size_t occupied = 0;
  std::vector<std::uint32_t> grid = Occupancy(pts, g, occupied);
  Close(grid, g.width, g.height);
  std::vector<detail::RawPolygon> valid = detail::TraceOccupancy(grid, g.width, g.height, g.min, g.cell);
  detail::FinishedPolygons done = detail::FinishPolygons(std::move(valid), rms_m, config);
  out.polygons = std::move(done.polygons);
  if (out.polygons.empty()) out.status = OutlineStatus::kTooSmall;
  return out;
}

}  // namespace facet::polygon
