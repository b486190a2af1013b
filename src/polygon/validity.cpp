// FindDefect: the validity test every output polygon passes (polygon2d.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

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

// Whether edges e and f (bounding boxes overlapping) cross, touch or fold onto each other.
bool PairCrosses(const Edge& e, const Edge& f) {
  if (Adjacent(e, f)) return e.ring_size != 3 && AdjacentOverlap(e, f);  // a triangle folds nowhere
  return SegmentsIntersect(e.a, e.b, f.a, f.b);
}

bool BoxesOverlap(const Edge& e, const Edge& f) {
  return f.x_min <= e.x_max && e.x_min <= f.x_max && f.y_min <= e.y_max && e.y_min <= f.y_max;
}

// Sorts the edges by x_min and sweeps: only pairs whose x-intervals overlap are tested.
bool SweepCrossing(std::vector<Edge>& edges) {
  std::sort(edges.begin(), edges.end(), [](const Edge& l, const Edge& r) { return l.x_min < r.x_min; });
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    for (std::size_t j = i + 1; j < edges.size() && edges[j].x_min <= e.x_max; ++j) {
      const Edge& f = edges[j];
      if (f.y_min > e.y_max || f.y_max < e.y_min) continue;
      if (PairCrosses(e, f)) return true;
    }
  }
  return false;
}

// A uniform grid of about one cell per edge: each edge is listed in the cells its bounding box
// covers, and a pair is tested in one cell only, the one holding the lower corner of the
// intersection of their boxes (both edges are listed there). Linear for edges of similar length;
// nullopt when the edges would fill more than kGridListsPerEdge list entries per edge (a few
// long edges): then the sweep decides.
std::optional<bool> GridCrossing(const std::vector<Edge>& edges) {
  constexpr std::size_t kGridListsPerEdge = 8;
  double x0 = edges[0].x_min, y0 = edges[0].y_min, x1 = edges[0].x_max, y1 = edges[0].y_max;
  for (const Edge& e : edges) {
    x0 = std::min(x0, e.x_min);
    y0 = std::min(y0, e.y_min);
    x1 = std::max(x1, e.x_max);
    y1 = std::max(y1, e.y_max);
  }
  const double w = x1 - x0, h = y1 - y0;
  if (!(w > 0.0) || !(h > 0.0) || !std::isfinite(w * h)) return std::nullopt;
  const double cell = std::sqrt(w * h / static_cast<double>(edges.size()));
  const auto cols = static_cast<std::uint32_t>(std::clamp(std::ceil(w / cell), 1.0, double(edges.size())));
  const auto rows = static_cast<std::uint32_t>(std::clamp(std::ceil(h / cell), 1.0, double(edges.size())));
  const double sx = cols / w, sy = rows / h;
  auto col = [&](double x) { return std::min<std::uint32_t>(static_cast<std::uint32_t>((x - x0) * sx), cols - 1); };
  auto row = [&](double y) { return std::min<std::uint32_t>(static_cast<std::uint32_t>((y - y0) * sy), rows - 1); };
  // Counting sort of the (cell, edge) entries: count, prefix sums, fill.
  std::vector<std::uint32_t> start(std::size_t{cols} * rows + 1, 0);
  std::size_t entries = 0;
  for (const Edge& e : edges) {
    const std::uint32_t c0 = col(e.x_min), c1 = col(e.x_max), r0 = row(e.y_min), r1 = row(e.y_max);
    entries += std::size_t{c1 - c0 + 1} * (r1 - r0 + 1);
    if (entries > kGridListsPerEdge * edges.size()) return std::nullopt;
    for (std::uint32_t r = r0; r <= r1; ++r)
      for (std::uint32_t c = c0; c <= c1; ++c) ++start[std::size_t{r} * cols + c + 1];
  }
  for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
  std::vector<std::uint32_t> list(entries), fill(start.begin(), start.end() - 1);
  for (std::uint32_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    const std::uint32_t c0 = col(e.x_min), c1 = col(e.x_max), r0 = row(e.y_min), r1 = row(e.y_max);
    for (std::uint32_t r = r0; r <= r1; ++r)
      for (std::uint32_t c = c0; c <= c1; ++c) list[fill[std::size_t{r} * cols + c]++] = i;
  }
  for (std::uint32_t r = 0; r < rows; ++r)
    for (std::uint32_t c = 0; c < cols; ++c) {
      const std::size_t cell_id = std::size_t{r} * cols + c;
      for (std::uint32_t a = start[cell_id]; a < start[cell_id + 1]; ++a) {
        const Edge& e = edges[list[a]];
        for (std::uint32_t b = a + 1; b < start[cell_id + 1]; ++b) {
          const Edge& f = edges[list[b]];
          if (!BoxesOverlap(e, f)) continue;
          if (col(std::max(e.x_min, f.x_min)) != c || row(std::max(e.y_min, f.y_min)) != r) continue;
          if (PairCrosses(e, f)) return true;
        }
      }
    }
  return false;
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
  // Small polygons: the sweep; larger ones the grid (linear), the sweep where it declines.
  constexpr std::size_t kGridFromEdges = 48;
  std::optional<bool> crossing;
  if (edges.size() >= kGridFromEdges) crossing = GridCrossing(edges);
  if (!crossing) crossing = SweepCrossing(edges);
  if (*crossing) return PolygonDefect::kIntersection;
  // No ring touches another: one vertex decides containment.
  for (std::size_t h = 0; h < polygon.holes.size(); ++h) {
    if (!PointInRing(polygon.outer, polygon.holes[h][0])) return PolygonDefect::kHoleOutside;
    for (std::size_t k = 0; k < polygon.holes.size(); ++k)
      if (k != h && PointInRing(polygon.holes[k], polygon.holes[h][0])) return PolygonDefect::kHolesNested;
  }
  return PolygonDefect::kNone;
}

}  // namespace facet::polygon
