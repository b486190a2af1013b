#pragma once
// The rings of one region lifted onto its plane, rings certainly below their area filter skipped
// (outline_organized.cpp).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "label_contours.hpp"
#include "plane_lifter.hpp"
#include "facet/polygon/outline.hpp"

namespace facet::polygon::detail {

using Span2 = std::span<const Eigen::Vector2d>;

// The rings of one region as views into the frame-wide image and lifted vertex arrays.
struct RegionRings {
  std::vector<Span2> image;  // image positions: containment tests and the simplification
  std::vector<Span2> plane;  // the same vertices lifted, in plane coordinates (empty when skipped)
  std::vector<char> outer;
  std::vector<char> skipped;       // below its area filter by its bounding box: not lifted, dropped
  std::vector<double> plane_area;  // |signed area| of the lifted rings [m²]
  bool mirrored = false;     // the lift reverses orientations (seen from behind the normal)
};

// Lifts every ring of a region into `image` / `lifted` (frame-wide, indexed like the traced
// vertices), except rings certainly below their area filter (holes: min_hole_area_m2, outer
// rings: min_polygon_area_m2), which are marked skipped; false when a vertex cannot be lifted or
// orientations disagree.
bool LiftRings(const CornerRings& traced, const std::vector<std::uint32_t>& ring_ids, const PlaneLifter& lift,
               const std::array<std::int32_t, 4>& dropped_box, const OutlineConfig& config,
               std::vector<Eigen::Vector2d>& image, std::vector<Eigen::Vector2d>& lifted, RegionRings& out);

}  // namespace facet::polygon::detail
