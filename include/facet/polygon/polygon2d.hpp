#pragma once
/// \file Polygons with holes in a plane's 2D frame, and the validity every output polygon of the
/// module satisfies: simple rings of >= 3 distinct vertices, no two rings touching or crossing,
/// outer ring counter-clockwise, holes clockwise, strictly inside the outer ring and disjoint.
#include <Eigen/Core>
#include <compare>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace facet::polygon {

/// A closed ring: vertex i connects to vertex (i + 1) mod size; the first vertex is not repeated.
using Ring2 = std::vector<Eigen::Vector2d>;

struct Polygon2 {
  Ring2 outer;               ///< [m] counter-clockwise (positive signed area)
  std::vector<Ring2> holes;  ///< [m] each clockwise
};

/// Signed area by the shoelace formula [m²]: > 0 counter-clockwise.
double SignedArea(const Ring2& ring);
/// The same on a view of a ring's vertices.
double SignedArea(std::span<const Eigen::Vector2d> ring);
/// Area of the outer ring minus the areas of the holes [m²].
double Area(const Polygon2& polygon);
/// Vertices of all rings.
std::size_t VertexCount(const Polygon2& polygon);
/// Even-odd point in ring; points on the boundary count as either.
bool PointInRing(const Ring2& ring, const Eigen::Vector2d& p);
bool PointInRing(std::span<const Eigen::Vector2d> ring, const Eigen::Vector2d& p);
/// Inside the outer ring and inside no hole.
bool PointInPolygon(const Polygon2& polygon, const Eigen::Vector2d& p);
/// Distance from p to the nearest edge of any ring [m].
double DistanceToBoundary(const Polygon2& polygon, const Eigen::Vector2d& p);

/// Why a polygon is not valid.
enum class PolygonDefect : std::uint8_t {
  kNone,
  kTooFewVertices,    ///< a ring with fewer than 3 vertices
  kNonFinite,         ///< a NaN or infinite coordinate
  kDuplicateVertex,   ///< two consecutive vertices coincide
  kZeroArea,          ///< a ring of zero signed area
  kWrongOrientation,  ///< outer not counter-clockwise, or a hole not clockwise
  kIntersection,      ///< two edges (of one ring or of two rings) touch or cross
  kHoleOutside,       ///< a hole not inside the outer ring
  kHolesNested,       ///< a hole inside another hole
};
/// "none", "too_few_vertices", "non_finite", "duplicate_vertex", "zero_area",
/// "wrong_orientation", "intersection", "hole_outside", "holes_nested".
std::string ToString(PolygonDefect defect);

/// The first defect found, kNone for a valid polygon. O(n log n + k) for n edges of which k pairs
/// overlap in x (sort and sweep), exact for the orientation tests up to rounding of doubles.
PolygonDefect FindDefect(const Polygon2& polygon);
inline bool IsValid(const Polygon2& polygon) { return FindDefect(polygon) == PolygonDefect::kNone; }

/// One edge of a polygon: ring 0 is the outer ring, ring k the hole k − 1; edge i joins vertex i
/// to vertex (i + 1) mod size.
struct EdgeRef {
  std::uint32_t ring = 0;
  std::uint32_t edge = 0;
  friend auto operator<=>(const EdgeRef&, const EdgeRef&) = default;  ///< by ring, then edge
};
/// Every edge that touches or crosses another edge where it must not (the pairs for which
/// FindDefect reports kIntersection: non-adjacent edges with a common point, adjacent ones folding
/// back), each once, ordered by ring and edge; empty when there is none or a ring has fewer than 2
/// vertices. The other defects are not looked for.
std::vector<EdgeRef> CrossingEdges(const Polygon2& polygon);

/// True when the closed segments ab and cd have a point in common (touching counts).
bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d);

}  // namespace facet::polygon
