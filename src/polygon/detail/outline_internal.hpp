#pragma once
// Shared steps of the outline methods (outline.hpp).
#include <vector>

#include "facet/polygon/outline.hpp"

namespace facet::polygon::detail {

/// A valid, unsimplified polygon of the grid method and its cell size [m].
struct RawPolygon {
  Polygon2 polygon;
  double cell_m = 0.0;
};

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
/// polygons, for the caller to outline from their points.
void OutlineOrganized(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                      const std::vector<Plane>& planes, const OutlineConfig& config,
                      std::vector<RegionOutline>& regions);

}  // namespace facet::polygon::detail
