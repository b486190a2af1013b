// Area filters and the noise-tied simplification of raw outlines (detail/outline_internal.hpp).
#include <algorithm>
#include <cmath>

#include "detail/outline_internal.hpp"
#include "facet/polygon/simplify.hpp"

namespace facet::polygon::detail {

FinishedPolygons FinishPolygons(std::vector<RawPolygon> raw, double rms_m, const OutlineConfig& config) {
  FinishedPolygons out;
  bool any_input = false;
  for (RawPolygon& r : raw) {
    any_input = true;
    std::vector<Ring2> holes;
    for (Ring2& hole : r.polygon.holes)
      if (std::abs(SignedArea(hole)) >= config.min_hole_area_m2) holes.push_back(std::move(hole));
    r.polygon.holes = std::move(holes);
    if (Area(r.polygon) < config.min_polygon_area_m2) continue;
    const double tolerance = std::max({config.min_tolerance_m, config.simplify_pixels * r.cell_m,
                                       config.simplify_sigmas * rms_m});
    SimplifyResult s = SimplifyPolygon(r.polygon, tolerance);
    out.tolerance_m = std::max(out.tolerance_m, s.tolerance_used_m);
    out.polygons.push_back(std::move(s.polygon));
  }
  std::sort(out.polygons.begin(), out.polygons.end(),
            [](const Polygon2& a, const Polygon2& b) { return Area(a) > Area(b); });
  out.all_too_small = any_input && out.polygons.empty();
  return out;
}

}  // namespace facet::polygon::detail
