// The rings of one region lifted onto its plane (detail/lift_rings.hpp).
#include "detail/lift_rings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "facet/polygon/polygon2d.hpp"

namespace facet::polygon::detail {
namespace {

// Whether a ring is certainly below `min_area` [m²] on the plane: the lift of its image bounding
// box encloses the lifted ring (a lift maps the box's inside onto the inside of its image), and
// with a homography the box lifts to the quadrilateral of its lifted corners, so that
// quadrilateral's area bounds the ring's. The interpolated rays (no camera model) are only close
// to a perspective map: there the box must be below half the area. False when a corner does not lift.
bool CertainlyBelow(const CornerRings& traced, const CornerRing& ring, const PlaneLifter& lift, double min_area) {
  if (!(min_area > 0.0)) return false;
  std::int32_t x0 = traced.vertices[ring.first].x, x1 = x0, y0 = traced.vertices[ring.first].y, y1 = y0;
  for (std::uint32_t a = ring.first + 1; a < ring.first + ring.count; ++a) {
    const CornerVertex& c = traced.vertices[a];
    x0 = std::min(x0, c.x);
    x1 = std::max(x1, c.x);
    y0 = std::min(y0, c.y);
    y1 = std::max(y1, c.y);
  }
  // Corners of the box, each with its nearest pixel (only the interpolated rays need it).
  std::array<CornerVertex, 4> box{{{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}}};
  if (!lift.exact())
    for (CornerVertex& c : box) c.pixel = lift.rays().PixelNear(c.x, c.y);
  std::array<Eigen::Vector2d, 4> q;
  for (std::size_t k = 0; k < 4; ++k) {
    const auto p = lift.Lift(box[k]);
    if (!p) return false;
    q[k] = *p;
  }
  const double area = std::abs(SignedArea(Span2(q.data(), q.size())));
  return area < (lift.exact() ? 1.0 : 0.5) * min_area;
}

}  // namespace

// Lifts every ring of a region into `image` / `lifted` (frame-wide, indexed like the traced
// vertices), except rings certainly below their area filter (holes: min_hole_area_m2, outer
// rings: min_polygon_area_m2), which are marked skipped; false when a vertex cannot be lifted or
// orientations disagree.
bool LiftRings(const CornerRings& traced, const std::vector<std::uint32_t>& ring_ids, const PlaneLifter& lift,
               const std::array<std::int32_t, 4>& dropped_box, const OutlineConfig& config,
               std::vector<Eigen::Vector2d>& image, std::vector<Eigen::Vector2d>& lifted, RegionRings& out) {
  // Every ring lies in the bounding box of the region's outer rings: one bound of the area per
  // pixel over it lets most tiny rings (noise specks, dropouts) be skipped from their pixel area
  // alone, without lifting their box (CertainlyBelow). The box includes the single-pixel islands
  // dropped while tracing (`dropped_box`), so it is the box of every outer ring of the region.
  std::int32_t x0 = dropped_box[0], y0 = dropped_box[1], x1 = dropped_box[2], y1 = dropped_box[3];
  for (const std::uint32_t r : ring_ids) {
    const CornerRing& ring = traced.rings[r];
    if (!(ring.signed_area_px > 0.0)) continue;
    for (std::uint32_t a = ring.first; a < ring.first + ring.count; ++a) {
      x0 = std::min(x0, traced.vertices[a].x);
      x1 = std::max(x1, traced.vertices[a].x);
      y0 = std::min(y0, traced.vertices[a].y);
      y1 = std::max(y1, traced.vertices[a].y);
    }
  }
  const double per_pixel = x0 <= x1 ? lift.MaxAreaPerPixel(x0 / double(kCornerScale), y0 / double(kCornerScale),
                                                           x1 / double(kCornerScale), y1 / double(kCornerScale))
                                    : std::numeric_limits<double>::infinity();
  const bool in_front = x0 <= x1 && lift.InFrontOnBox(x0 / double(kCornerScale), y0 / double(kCornerScale),
                                                     x1 / double(kCornerScale), y1 / double(kCornerScale));
  double largest = 0.0;
  for (const std::uint32_t r : ring_ids) {
    const CornerRing& ring = traced.rings[r];
    const bool outer = ring.signed_area_px > 0.0;
    const Span2 im(image.data() + ring.first, ring.count), pl(lifted.data() + ring.first, ring.count);
    out.outer.push_back(outer ? 1 : 0);
    const double min_area = outer ? config.min_polygon_area_m2 : config.min_hole_area_m2;
    const bool below = std::abs(ring.signed_area_px) * per_pixel < min_area || CertainlyBelow(traced, ring, lift, min_area);
    // A skipped hole's image is never read; a skipped outer ring's still decides which holes it holds.
    if (!below || outer)
      for (std::uint32_t a = ring.first; a < ring.first + ring.count; ++a) image[a] = traced.vertices[a].Image();
    out.image.push_back(below && !outer ? Span2() : im);
    if (below) {
      out.plane.push_back({});
      out.skipped.push_back(1);
      out.plane_area.push_back(0.0);
      continue;
    }
    if (in_front) {  // every ring lies in the outer rings' box
      for (std::uint32_t a = ring.first; a < ring.first + ring.count; ++a) lifted[a] = lift.LiftInFront(image[a]);
    } else {
      for (std::uint32_t a = ring.first; a < ring.first + ring.count; ++a) {
        const auto p = lift.Lift(traced.vertices[a]);
        if (!p) return false;
        lifted[a] = *p;
      }
    }
    const double area = SignedArea(pl);
    if (outer && ring.signed_area_px > largest) {
      largest = ring.signed_area_px;
      out.mirrored = area < 0.0;
    }
    out.plane.push_back(pl);
    out.skipped.push_back(0);
    out.plane_area.push_back(area);
  }
  if (largest == 0.0) {  // no outer ring lifted: every part is below the area filter (or none)
    for (std::size_t r = 0; r < out.plane.size(); ++r) out.skipped[r] = 1;
    return true;
  }
  // A perspective map keeps or mirrors every orientation: all lifted rings must agree.
  for (std::size_t r = 0; r < out.plane.size(); ++r) {
    if (out.skipped[r]) continue;
    if ((out.plane_area[r] > 0.0) != (static_cast<bool>(out.outer[r]) != out.mirrored)) return false;
    out.plane_area[r] = std::abs(out.plane_area[r]);
  }
  return true;
}

}  // namespace facet::polygon::detail
