// FindDefect: the validity test every output polygon passes (polygon2d.hpp).
#include <algorithm>
#include <cmath>

#include "facet/polygon/polygon2d.hpp"

namespace facet::polygon {
namespace {

double Orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// c is on the closed segment ab, given that a, b, c are collinear.
bool OnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
         c.y() <= std::max(a.y(), b.y());
}

struct Edge {
  std::uint32_t ring = 0;
  std::uint32_t index = 0;
  std::uint32_t ring_size = 0;
  Eigen::Vector2d a, b;
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
};

bool Adjacent(const Edge& e, const Edge& f) {
  if (e.ring != f.ring) return false;
  return (e.index + 1) % e.ring_size == f.index || (f.index + 1) % f.ring_size == e.index;
}

// Adjacent edges meet only in their shared vertex unless one folds back onto the other.
bool AdjacentOverlap(const Edge& e, const Edge& f) {
  const Edge& first = (e.index + 1) % e.ring_size == f.index ? e : f;
  const Edge& second = &first == &e ? f : e;
  const Eigen::Vector2d& p = first.a;
  const Eigen::Vector2d& q = first.b;  // == second.a
  const Eigen::Vector2d& r = second.b;
  if (Orient(p, q, r) != 0.0) return false;
  return (p - q).dot(r - q) > 0.0;  // a spike: r goes back along qp
}

PolygonDefect RingDefect(const Ring2& ring) {
  if (ring.size() < 3) return PolygonDefect::kTooFewVertices;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (!std::isfinite(ring[i].x()) || !std::isfinite(ring[i].y())) return PolygonDefect::kNonFinite;
    if (ring[i] == ring[(i + 1) % ring.size()]) return PolygonDefect::kDuplicateVertex;
  }
  if (SignedArea(ring) == 0.0) return PolygonDefect::kZeroArea;
  return PolygonDefect::kNone;
}

}  // namespace

bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double o1 = Orient(a, b, c), o2 = Orient(a, b, d), o3 = Orient(c, d, a), o4 = Orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  if (o1 == 0.0 && OnSegment(a, b, c)) return true;
  if (o2 == 0.0 && OnSegment(a, b, d)) return true;
  if (o3 == 0.0 && OnSegment(c, d, a)) return true;
  if (o4 == 0.0 && OnSegment(c, d, b)) return true;
  return false;
}

PolygonDefect FindDefect(const Polygon2& polygon) {
  std::vector<const Ring2*> rings{&polygon.outer};
  for (const Ring2& hole : polygon.holes) rings.push_back(&hole);
  for (const Ring2* ring : rings)
    if (const PolygonDefect d = RingDefect(*ring); d != PolygonDefect::kNone) return d;
  if (SignedArea(polygon.outer) <= 0.0) return PolygonDefect::kWrongOrientation;
  for (const Ring2& hole : polygon.holes)
    if (SignedArea(hole) >= 0.0) return PolygonDefect::kWrongOrientation;

  // Sort the edges by x_min and sweep: only pairs whose x-intervals overlap are tested.
  std::vector<Edge> edges;
  edges.reserve(VertexCount(polygon));
  for (std::uint32_t r = 0; r < rings.size(); ++r) {
    const Ring2& ring = *rings[r];
    const auto n = static_cast<std::uint32_t>(ring.size());
    for (std::uint32_t i = 0; i < n; ++i) {
      Edge e{r, i, n, ring[i], ring[(i + 1) % n]};
      e.x_min = std::min(e.a.x(), e.b.x());
      e.x_max = std::max(e.a.x(), e.b.x());
      e.y_min = std::min(e.a.y(), e.b.y());
      e.y_max = std::max(e.a.y(), e.b.y());
      edges.push_back(e);
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& l, const Edge& r) { return l.x_min < r.x_min; });
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    for (std::size_t j = i + 1; j < edges.size() && edges[j].x_min <= e.x_max; ++j) {
      const Edge& f = edges[j];
      if (f.y_min > e.y_max || f.y_max < e.y_min) continue;
      if (Adjacent(e, f)) {
        if (e.ring_size == 3) continue;  // a triangle of non-zero area folds nowhere
        if (AdjacentOverlap(e, f)) return PolygonDefect::kIntersection;
        continue;
      }
      if (SegmentsIntersect(e.a, e.b, f.a, f.b)) return PolygonDefect::kIntersection;
    }
  }
  // No ring touches another: one vertex decides containment.
  for (std::size_t h = 0; h < polygon.holes.size(); ++h) {
    if (!PointInRing(polygon.outer, polygon.holes[h][0])) return PolygonDefect::kHoleOutside;
    for (std::size_t k = 0; k < polygon.holes.size(); ++k)
      if (k != h && PointInRing(polygon.holes[k], polygon.holes[h][0])) return PolygonDefect::kHolesNested;
  }
  return PolygonDefect::kNone;
}

}  // namespace facet::polygon
