#include "facet/polygon/polygon2d.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace facet::polygon {

double SignedArea(const Ring2& ring) { return SignedArea(std::span<const Eigen::Vector2d>(ring)); }

double SignedArea(std::span<const Eigen::Vector2d> ring) {
  const std::size_t n = ring.size();
  if (n < 3) return 0.0;
  // Shoelace relative to the first vertex: keeps precision for rings far from the origin.
  double twice = 0.0;
  const Eigen::Vector2d o = ring[0];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector2d a = ring[i] - o;
    const Eigen::Vector2d b = ring[i + 1] - o;
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

double Area(const Polygon2& polygon) {
  double area = std::abs(SignedArea(polygon.outer));
  for (const Ring2& hole : polygon.holes) area -= std::abs(SignedArea(hole));
  return area;
}

std::size_t VertexCount(const Polygon2& polygon) {
  std::size_t n = polygon.outer.size();
  for (const Ring2& hole : polygon.holes) n += hole.size();
  return n;
}

bool PointInRing(const Ring2& ring, const Eigen::Vector2d& p) {
  return PointInRing(std::span<const Eigen::Vector2d>(ring), p);
}

bool PointInRing(std::span<const Eigen::Vector2d> ring, const Eigen::Vector2d& p) {
  bool inside = false;
  const std::size_t n = ring.size();
  if (n == 0) return false;
  // Edge (i − 1, i) crosses the row of p when vertices i − 1 and i lie on different sides of it.
  // The sides are found four vertices at a time (one bit each); only the crossing edges are
  // intersected, with the same arithmetic per edge as one at a time.
  const auto cross = [&](std::size_t i) {
    const Eigen::Vector2d& a = ring[i];
    const Eigen::Vector2d& b = ring[i == 0 ? n - 1 : i - 1];
    const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
    if (p.x() < x) inside = !inside;
  };
  unsigned prev = ring[n - 1].y() > p.y() ? 1u : 0u;  // the side of vertex i − 1
  std::size_t i = 0;
#if defined(__SSE2__)
  const __m128d py = _mm_set1_pd(p.y());
  const double* d = ring.data()->data();  // x0, y0, x1, y1, … (Eigen vectors are contiguous)
  for (; i + 4 <= n; i += 4) {
    const __m128d y01 = _mm_unpackhi_pd(_mm_loadu_pd(d + 2 * i), _mm_loadu_pd(d + 2 * i + 2));
    const __m128d y23 = _mm_unpackhi_pd(_mm_loadu_pd(d + 2 * i + 4), _mm_loadu_pd(d + 2 * i + 6));
    const auto above = static_cast<unsigned>(_mm_movemask_pd(_mm_cmpgt_pd(y01, py)) |
                                             (_mm_movemask_pd(_mm_cmpgt_pd(y23, py)) << 2));
    for (unsigned change = (above ^ ((above << 1) | prev)) & 0xFu; change != 0; change &= change - 1)
      cross(i + static_cast<std::size_t>(std::countr_zero(change)));
    prev = above >> 3;
  }
#endif
  for (; i < n; ++i) {
    const unsigned above = ring[i].y() > p.y() ? 1u : 0u;
    if (above != prev) cross(i);
    prev = above;
  }
  return inside;
}

bool PointInPolygon(const Polygon2& polygon, const Eigen::Vector2d& p) {
  if (!PointInRing(polygon.outer, p)) return false;
  for (const Ring2& hole : polygon.holes)
    if (PointInRing(hole, p)) return false;
  return true;
}

namespace {
double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}
double RingDistance(const Ring2& ring, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
    best = std::min(best, SegmentDistance(p, ring[j], ring[i]));
  return best;
}
}  // namespace

double DistanceToBoundary(const Polygon2& polygon, const Eigen::Vector2d& p) {
  double best = polygon.outer.empty() ? std::numeric_limits<double>::infinity() : RingDistance(polygon.outer, p);
  for (const Ring2& hole : polygon.holes)
    if (!hole.empty()) best = std::min(best, RingDistance(hole, p));
  return best;
}

std::string ToString(PolygonDefect defect) {
  switch (defect) {
    case PolygonDefect::kNone: return "none";
    case PolygonDefect::kTooFewVertices: return "too_few_vertices";
    case PolygonDefect::kNonFinite: return "non_finite";
    case PolygonDefect::kDuplicateVertex: return "duplicate_vertex";
    case PolygonDefect::kZeroArea: return "zero_area";
    case PolygonDefect::kWrongOrientation: return "wrong_orientation";
    case PolygonDefect::kIntersection: return "intersection";
    case PolygonDefect::kHoleOutside: return "hole_outside";
    case PolygonDefect::kHolesNested: return "holes_nested";
  }
  return "unknown";
}

}  // namespace facet::polygon
