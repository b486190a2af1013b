#pragma once
/// \file 2D convex hull by Graham's scan, seed 000 algorithm 2: p0 = the point of minimum y
/// (leftmost on ties); the others sorted by polar angle counter-clockwise around p0, of equal
/// angles only the farthest kept; then a stack that pops while (next-to-top, top, p_i) makes a
/// non-left turn.
#include <vector>

#include "facet/polygon/polygon2d.hpp"

namespace facet::polygon {

enum class HullStatus : std::uint8_t {
  kOk,          ///< a hull of >= 3 vertices
  kTooFewPoints,///< fewer than 3 distinct finite points
  kCollinear,   ///< all points on one line: no area
};

struct ConvexHullResult {
  Ring2 hull;  ///< counter-clockwise, no three consecutive vertices collinear; empty unless kOk
  HullStatus status = HullStatus::kOk;
};

/// Non-finite points are ignored. O(n log n).
ConvexHullResult GrahamScan(const std::vector<Eigen::Vector2d>& points);

}  // namespace facet::polygon
