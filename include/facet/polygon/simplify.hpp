#pragma once
/// \file Ring simplification by Douglas–Peucker, and the validity-preserving variant used for
/// outlines: simplify every ring of a polygon; when the result is not valid (a shortcut crossed
/// another edge), retry with half the tolerance, down to the unsimplified polygon.
#include "facet/polygon/polygon2d.hpp"

namespace facet::polygon {

/// Douglas–Peucker on a closed ring: keeps the two vertices farthest apart along the ring's
/// bounding diagonal as anchors, then recursively every vertex farther than `tolerance_m` from
/// the chord of its piece. Returns at least 3 vertices when the input has them.
Ring2 SimplifyRing(const Ring2& ring, double tolerance_m);
/// The same, as the ascending indices of the kept vertices.
std::vector<std::size_t> SimplifyRingIndices(const Ring2& ring, double tolerance_m);
std::vector<std::size_t> SimplifyRingIndices(std::span<const Eigen::Vector2d> ring, double tolerance_m);

/// Removes vertices whose two edges are collinear within |cross| <= eps·|e1|·|e2| (also spikes).
Ring2 RemoveCollinear(const Ring2& ring, double eps = 1e-12);

struct SimplifyResult {
  Polygon2 polygon;
  double tolerance_used_m = 0.0;  ///< the tolerance of the accepted attempt (0: unsimplified)
};
/// Simplifies every ring; a ring that collapses (< 3 vertices or zero area) is dropped when it is
/// a hole. `polygon` must be valid; the result is valid.
SimplifyResult SimplifyPolygon(const Polygon2& polygon, double tolerance_m, int max_attempts = 6);

}  // namespace facet::polygon
