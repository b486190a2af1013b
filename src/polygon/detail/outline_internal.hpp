#pragma once
// Shared steps of the outline methods (outline.hpp).
#include <vector>

#include "facet/polygon/outline.hpp"
#include "parallel.hpp"

namespace facet::polygon::detail {

/// A valid, unsimplified polygon of the grid method and its cell size [m].
struct RawPolygon {
  Polygon2 polygon;
  double cell_m = 0.0;
};

/// A grid over a plane region: cell (u, v) covers [min + (u, v)·cell, min + (u + 1, v + 1)·cell].
struct GridShape {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  double cell = 0.0;
  std::uint32_t width = 0, height = 0;
};
constexpr std::uint32_t kGridMargin = 2;  ///< empty cells around the content (room for a closing step)
/// The grid over [lo, hi] plus the margin with the given cell, grown by 1.25× until it has at
/// most max_cells cells; false when no such grid is found (non-finite or huge extents).
bool FitGrid(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double cell, std::size_t max_cells, GridShape& g);

/// The valid polygons of the occupied (non-zero) cells of a width×height grid whose cell (u, v)
/// covers [min + (u, v)·cell, min + (u + 1, v + 1)·cell] in the plane; unsimplified.
std::vector<RawPolygon> TraceOccupancy(const std::vector<std::uint32_t>& grid, std::uint32_t width,
                                       std::uint32_t height, const Eigen::Vector2d& min, double cell);

/// Drops holes below min_hole_area_m2 and polygons below min_polygon_area_m2, then simplifies with
/// τ = max(min_tolerance_m, simplify_pixels·cell, simplify_sigmas·rms). Largest first.
struct FinishedPolygons {
  std::vector<Polygon2> polygons;
  double tolerance_m = 0.0;  ///< largest τ used
  bool all_too_small = false;
};
FinishedPolygons FinishPolygons(std::vector<RawPolygon> raw, double rms_m, const OutlineConfig& config);

/// Concave outlines of organized clouds for every region with a usable plane; regions whose
/// traced rings do not lift to valid polygons are left with used_grid_fallback = true and no
/// polygons, for the caller to outline from their points. The trace is serial; the regions and
/// their parts run as tasks when `par` allows (the same output).
void OutlineOrganized(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                      const std::vector<Plane>& planes, const OutlineConfig& config, const Parallel& par,
                      std::vector<RegionOutline>& regions);

}  // namespace facet::polygon::detail
