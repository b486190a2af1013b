#pragma once
/// \file Triangulation of a polygon with holes by ear clipping: holes are bridged into the outer
/// ring (rightmost hole vertex first, to the visible vertex found by a ray towards +u), then ears
/// are clipped from the resulting weakly simple ring. An ear test looks only at reflex (or
/// collinear) vertices; rings of 48 vertices or more find them in a uniform grid of about one
/// vertex per cell over the ear's bounding box instead of scanning the ring. Triangles are
/// counter-clockwise; their areas sum to the polygon's area.
#include <array>
#include <cstdint>
#include <vector>

#include "facet/polygon/polygon2d.hpp"

namespace facet::polygon {

struct Triangulation {
  /// Vertex indices into the polygon's vertices in the order outer, holes[0], holes[1], ...
  std::vector<std::array<std::uint32_t, 3>> triangles;
  bool complete = false;  ///< false when clipping stalled (an invalid input); triangles are partial
};

/// `polygon` should be valid (FindDefect == kNone). A polygon with n vertices and h holes gives
/// n + 2h − 2 triangles.
Triangulation Triangulate(const Polygon2& polygon);

/// All vertices in the order the triangle indices use.
std::vector<Eigen::Vector2d> FlattenVertices(const Polygon2& polygon);

}  // namespace facet::polygon
