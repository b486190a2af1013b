// FindDefect: the validity test every output polygon passes (polygon2d.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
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

// Edge `index` of ring `ring`, from a to b; `next` is the position (in the sweep's edge list) of
// the ring's following edge, so adjacency is two comparisons.
struct Edge {
  std::uint32_t ring = 0;
  std::uint32_t index = 0;
  std::uint32_t ring_size = 0;
  std::uint32_t next = 0;
  Eigen::Vector2d a, b;
};

// The edges of the rings in order, their vertices' bounding box and the edges' L1 lengths per axis.
struct EdgeList {
  std::vector<Edge> edges;
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero(),
                  length = Eigen::Vector2d::Zero();

  // Appends ring `r` (at least one vertex).
  void Add(const Ring2& ring, std::uint32_t r) {
    const auto n = static_cast<std::uint32_t>(ring.size());
    const auto base = static_cast<std::uint32_t>(edges.size());
    if (base == 0) lo = hi = ring[0];
    for (std::uint32_t i = 0; i < n; ++i) {
      const Eigen::Vector2d& a = ring[i];
      const Eigen::Vector2d& b = ring[i + 1 < n ? i + 1 : 0];
      lo = lo.cwiseMin(a);
      hi = hi.cwiseMax(a);
      length += (b - a).cwiseAbs();
      edges.push_back({r, i, n, base + (i + 1 < n ? i + 1 : 0), a, b});
    }
  }
};

// An edge's bounding box (x: the sweep's axis, y: the other), what the sweep reads for every
// pair it looks at (the edge itself only for the pairs whose boxes overlap).
struct EdgeBox {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  std::uint32_t edge = 0;
};

// Edges at positions ie and jf of the list.
bool Adjacent(const Edge& e, std::uint32_t ie, const Edge& f, std::uint32_t jf) {
  return e.next == jf || f.next == ie;
}

// Adjacent edges meet only in their shared vertex unless one folds back onto the other.
bool AdjacentOverlap(const Edge& e, const Edge& f, std::uint32_t jf) {
  const Edge& first = e.next == jf ? e : f;
  const Edge& second = &first == &e ? f : e;
  const Eigen::Vector2d& p = first.a;
  const Eigen::Vector2d& q = first.b;  // == second.a
  const Eigen::Vector2d& r = second.b;
  if (Orient(p, q, r) != 0.0) return false;
  return (p - q).dot(r - q) > 0.0;  // a spike: r goes back along qp
}

// The ring's own defects; its signed area in `area` (computed once: the orientation test uses it).
PolygonDefect RingDefect(const Ring2& ring, double& area) {
  area = 0.0;
  const std::size_t n = ring.size();
  if (n < 3) return PolygonDefect::kTooFewVertices;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(ring[i].x()) || !std::isfinite(ring[i].y())) return PolygonDefect::kNonFinite;
    if (ring[i] == ring[i + 1 < n ? i + 1 : 0]) return PolygonDefect::kDuplicateVertex;
  }
  area = SignedArea(ring);
  if (area == 0.0) return PolygonDefect::kZeroArea;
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

namespace {

// Order the edges along one axis and sweep: only pairs whose intervals on it overlap are tested,
// then their boxes. Every pair whose boxes overlap is tested whatever the axis and the order among
// equal keys, so the pairs found depend on neither. The axis: the one along which the
// edges are shorter relative to the polygon's extent (fewer overlapping intervals per edge; a
// wall's long horizontal borders overlap in x, not in y). `on_crossing(e, f)` is called for each
// pair of edges that touch or cross where they should not (non-adjacent edges with a common point,
// adjacent ones folding back); it returns false to stop the sweep.
template <typename OnCrossing>
void SweepEdges(const EdgeList& list, OnCrossing&& on_crossing) {
  const std::vector<Edge>& edges = list.edges;
  if (edges.empty()) return;
  const Eigen::Vector2d &lo = list.lo, &hi = list.hi, &length = list.length;
  const Eigen::Vector2d extent = hi - lo;
  const int axis = length.x() * extent.y() <= length.y() * extent.x() ? 0 : 1, other = 1 - axis;
  // The edges are ordered by their interval's start: first by a bucket of it (about one edge per
  // bucket over the extent, a counting sort; the buckets are monotone in the start), then within
  // the buckets.
  if (edges.size() >= std::numeric_limits<std::uint32_t>::max()) return;  // indices are 32-bit
  const auto count_edges = static_cast<std::uint32_t>(edges.size());
  const double top = static_cast<double>(count_edges - 1);
  const double scale = extent[axis] > 0.0 && std::isfinite(extent[axis]) ? top / extent[axis] : 0.0;
  const double origin = lo[axis];
  const auto bucket = [&](double x) -> std::uint32_t {
    const double b = (x - origin) * scale;
    if (!(b > 0.0)) return 0;  // also NaN
    return static_cast<std::uint32_t>(std::min(b, top));
  };
  // One allocation: the bucket starts, then each edge's bucket.
  std::vector<std::uint32_t> scratch(2 * std::size_t{count_edges} + 1, 0);
  const std::span<std::uint32_t> start(scratch.data(), std::size_t{count_edges} + 1),
      cell(scratch.data() + count_edges + 1, count_edges);
  for (std::uint32_t i = 0; i < count_edges; ++i) {
    cell[i] = bucket(std::min(edges[i].a[axis], edges[i].b[axis]));
    ++start[cell[i] + 1];
  }
  for (std::uint32_t c = 1; c <= count_edges; ++c) start[c] += start[c - 1];
  std::vector<EdgeBox> boxes(count_edges);
  for (std::uint32_t i = 0; i < count_edges; ++i) {
    const Edge& e = edges[i];
    boxes[start[cell[i]]++] = {std::min(e.a[axis], e.b[axis]), std::max(e.a[axis], e.b[axis]),
                               std::min(e.a[other], e.b[other]), std::max(e.a[other], e.b[other]), i};
  }
  // Out of order only within a bucket: an insertion sort finishes the order by x_min in about
  // one pass. Crowded buckets (a far outlier vertex stretching the extent) would make it
  // quadratic: past a budget of moves a comparison sort takes over.
  const auto by_start = [](const EdgeBox& l, const EdgeBox& r) { return l.x_min < r.x_min; };
  std::size_t budget = 8 * std::size_t{count_edges};
  for (std::size_t i = 1; i < boxes.size(); ++i) {
    if (!(boxes[i].x_min < boxes[i - 1].x_min)) continue;
    const EdgeBox moved = boxes[i];
    std::size_t j = i;
    for (; j > 0 && moved.x_min < boxes[j - 1].x_min && budget > 0; --j, --budget) boxes[j] = boxes[j - 1];
    boxes[j] = moved;
    if (budget == 0) {
      std::sort(boxes.begin(), boxes.end(), by_start);
      break;
    }
  }
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const EdgeBox& be = boxes[i];
    for (std::size_t j = i + 1; j < boxes.size() && boxes[j].x_min <= be.x_max; ++j) {
      const EdgeBox& bf = boxes[j];
      if (bf.y_min > be.y_max || bf.y_max < be.y_min) continue;
      const Edge& e = edges[be.edge];
      const Edge& f = edges[bf.edge];
      bool crossing = false;
      if (Adjacent(e, be.edge, f, bf.edge)) {
        if (e.ring_size == 3) continue;  // a triangle of non-zero area folds nowhere
        crossing = AdjacentOverlap(e, f, bf.edge);
      } else {
        crossing = SegmentsIntersect(e.a, e.b, f.a, f.b);
      }
      if (crossing && !on_crossing(EdgeRef{e.ring, e.index}, EdgeRef{f.ring, f.index})) return;
    }
  }
}

}  // namespace

std::vector<EdgeRef> CrossingEdges(const Polygon2& polygon) {
  if (polygon.outer.size() < 2) return {};
  for (const Ring2& hole : polygon.holes)
    if (hole.size() < 2) return {};
  EdgeList list;
  list.edges.reserve(VertexCount(polygon));
  list.Add(polygon.outer, 0);
  for (std::uint32_t k = 0; k < polygon.holes.size(); ++k) list.Add(polygon.holes[k], k + 1);
  std::vector<EdgeRef> out;
  SweepEdges(list, [&out](EdgeRef e, EdgeRef f) {
    out.push_back(e);
    out.push_back(f);
    return true;
  });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

PolygonDefect FindDefect(const Polygon2& polygon) {
  // Each ring's own defects in ring order, then the orientations, then crossings; the sweep's
  // edge list is built while the rings are checked (one pass over the vertices).
  EdgeList list;
  list.edges.reserve(VertexCount(polygon));
  bool wrong_orientation = false;  // reported after every ring's own defects
  for (std::size_t r = 0; r <= polygon.holes.size(); ++r) {
    const Ring2& ring = r == 0 ? polygon.outer : polygon.holes[r - 1];
    double area = 0.0;
    if (const PolygonDefect d = RingDefect(ring, area); d != PolygonDefect::kNone) return d;
    wrong_orientation = wrong_orientation || (r == 0 ? area <= 0.0 : area >= 0.0);
    list.Add(ring, static_cast<std::uint32_t>(r));
  }
  if (wrong_orientation) return PolygonDefect::kWrongOrientation;
  bool crossing = false;
  SweepEdges(list, [&crossing](EdgeRef, EdgeRef) {
    crossing = true;
    return false;
  });
  if (crossing) return PolygonDefect::kIntersection;
  // No ring touches another: one vertex decides containment. A point at or above a ring's highest
  // vertex, or below its lowest, is outside it (PointInRing counts no edge there: every vertex is
  // on one side of the point's row), so only the holes whose y-range holds the probe are walked.
  const std::size_t holes = polygon.holes.size();
  std::vector<std::pair<double, double>> y_range(holes);
  for (std::size_t k = 0; k < holes; ++k) {
    double y0 = polygon.holes[k][0].y(), y1 = y0;
    for (const Eigen::Vector2d& x : polygon.holes[k]) {
      y0 = std::min(y0, x.y());
      y1 = std::max(y1, x.y());
    }
    y_range[k] = {y0, y1};
  }
  for (std::size_t h = 0; h < holes; ++h) {
    const Eigen::Vector2d& probe = polygon.holes[h][0];
    if (!PointInRing(polygon.outer, probe)) return PolygonDefect::kHoleOutside;
    for (std::size_t k = 0; k < holes; ++k)
      if (k != h && probe.y() >= y_range[k].first && probe.y() < y_range[k].second &&
          PointInRing(polygon.holes[k], probe))
        return PolygonDefect::kHolesNested;
  }
  return PolygonDefect::kNone;
}

}  // namespace facet::polygon
