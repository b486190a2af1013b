// Ear clipping with hole bridging (triangulate.hpp).
#include "facet/polygon/triangulate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace facet::polygon {
namespace {

using Vec = Eigen::Vector2d;

double TurnOrient(const Vec& a, const Vec& b, const Vec& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

struct Node {
  std::uint32_t vertex;
  std::uint32_t prev, next;
};

class Clipper {
 public:
  /// `bridges`: the holes to be bridged (each adds two nodes).
  Clipper(const std::vector<Vec>& v, std::size_t bridges) : v_(v), copied_(v.size(), 0) {
    nodes_.reserve(v.size() + 2 * bridges);
  }

  // Appends a ring (vertex indices first..first+count−1) as a circular list; returns one node.
  std::uint32_t AddRing(std::uint32_t first, std::uint32_t count) {
    const auto base = static_cast<std::uint32_t>(nodes_.size());
    for (std::uint32_t k = 0; k < count; ++k)
      nodes_.push_back({first + k, base + (k == 0 ? count - 1 : k - 1), base + (k + 1 == count ? 0 : k + 1)});
    return base;
  }

  // Eberly's bridge: from the hole's rightmost vertex along +x to the nearest outer edge, then to
  // the visible vertex of that edge (or a reflex vertex inside the triangle that hides it).
  bool Bridge(std::uint32_t outer, std::uint32_t hole_node) {
    std::uint32_t m = hole_node;
    for (std::uint32_t k = nodes_[hole_node].next; k != hole_node; k = nodes_[k].next)
      if (P(k).x() > P(m).x()) m = k;
    const Vec& mp = P(m);
    double best_x = std::numeric_limits<double>::infinity();
    std::uint32_t candidate = kNone;
    std::uint32_t k = outer;
    do {
      const Vec& a = P(k);
      const Vec& b = P(nodes_[k].next);
      if (a.y() != b.y() && (a.y() <= mp.y()) != (b.y() <= mp.y())) {
        const double x = a.x() + (mp.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
        if (x >= mp.x() && x < best_x) {
          best_x = x;
          if (a.y() == mp.y())
            candidate = k;
          else if (b.y() == mp.y())
            candidate = nodes_[k].next;
          else
            candidate = a.x() > b.x() ? k : nodes_[k].next;
        }
      } else if (a.y() == mp.y() && a.x() >= mp.x() && a.x() < best_x) {
        best_x = a.x();
        candidate = k;
      }
      k = nodes_[k].next;
    } while (k != outer);
    if (candidate == kNone) return false;
    // A reflex vertex inside triangle (M, I, P) hides P: take the one nearest the ray's direction.
    const Vec i_pt(best_x, mp.y());
    const Vec& cp = P(candidate);
    std::uint32_t chosen = candidate;
    double best_tan = std::numeric_limits<double>::infinity();
    k = outer;
    // The triangle's bounding box first: most of a long ring is far from it.
    const double tri_y0 = std::min({mp.y(), cp.y()}), tri_y1 = std::max({mp.y(), cp.y()});
    const double tri_x1 = std::max(i_pt.x(), cp.x());
    // When the ray meets P itself (I == P) nothing can hide it.
    if (cp != i_pt) do {
      const Vec& q = P(k);
      if (q.x() >= mp.x() && q.x() <= tri_x1 && q.y() >= tri_y0 && q.y() <= tri_y1 && k != candidate && q != cp &&
          InTriangleClosed(mp, i_pt, cp, q) && IsReflex(k)) {
        const double tan = std::abs(q.y() - mp.y()) / std::max(q.x() - mp.x(), 1e-300);
        if (tan < best_tan || (tan == best_tan && q.x() < P(chosen).x())) {
          best_tan = tan;
          chosen = k;
        }
      }
      k = nodes_[k].next;
    } while (k != outer);
    // Of several nodes on the same point (earlier bridges), use one whose wedge contains M. Only
    // a vertex that a bridge has copied has several (the vertices of a valid polygon are distinct
    // points), so the walk is skipped for the others: its answer would be `chosen` itself.
    if (copied_[nodes_[chosen].vertex]) {
      k = outer;
      do {
        if (P(k) == P(chosen) && LocallyInside(k, mp)) {
          chosen = k;
          break;
        }
        k = nodes_[k].next;
      } while (k != outer);
    }
    Split(chosen, m);
    return true;
  }

  void Clip(std::uint32_t start, std::size_t count, Triangulation& out) {
    BuildGrid(start, count);
    std::uint32_t ear = start;
    std::size_t remaining = count;
    std::size_t stall = 0;
    while (remaining > 3) {
      const std::uint32_t a = nodes_[ear].prev, c = nodes_[ear].next;
      const double o = TurnOrient(P(a), P(ear), P(c));
      if (o == 0.0) {  // collinear or spike: drop without a triangle
        Unlink(ear);
        --remaining;
        ear = c;
        stall = 0;
        continue;
      }
      if (o > 0.0 && IsEar(ear)) {
        out.triangles.push_back({nodes_[a].vertex, nodes_[ear].vertex, nodes_[c].vertex});
        Unlink(ear);
        --remaining;
        ear = nodes_[c].next;
        stall = 0;
        continue;
      }
      ear = c;
      if (++stall > remaining) return;  // no ear in a full pass: invalid input
    }
    const std::uint32_t a = nodes_[ear].prev, c = nodes_[ear].next;
    if (TurnOrient(P(a), P(ear), P(c)) > 0.0) out.triangles.push_back({nodes_[a].vertex, nodes_[ear].vertex, nodes_[c].vertex});
    out.complete = true;
  }

  std::size_t size() const { return nodes_.size(); }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  const Vec& P(std::uint32_t node) const { return v_[nodes_[node].vertex]; }

  static bool InTriangleClosed(const Vec& a, const Vec& b, const Vec& c, const Vec& p) {
    const double o1 = TurnOrient(a, b, p), o2 = TurnOrient(b, c, p), o3 = TurnOrient(c, a, p);
    return (o1 >= 0 && o2 >= 0 && o3 >= 0) || (o1 <= 0 && o2 <= 0 && o3 <= 0);
  }
  bool IsReflex(std::uint32_t k) const { return TurnOrient(P(nodes_[k].prev), P(k), P(nodes_[k].next)) < 0.0; }
  // The diagonal from node k towards p starts inside the polygon's wedge at k.
  bool LocallyInside(std::uint32_t k, const Vec& p) const {
    const Vec& a = P(nodes_[k].prev);
    const Vec& b = P(k);
    const Vec& c = P(nodes_[k].next);
    if (TurnOrient(a, b, c) >= 0.0) return TurnOrient(b, c, p) >= 0.0 && TurnOrient(a, b, p) >= 0.0;
    return TurnOrient(b, c, p) >= 0.0 || TurnOrient(a, b, p) >= 0.0;
  }
  // No reflex (or collinear) vertex of the remaining ring inside triangle (a, b, c): for a
  // (weakly) simple ring, a convex vertex is then an ear. Large rings look the candidates up in a
  // grid of their vertices over the triangle's bounding box.
  bool IsEar(std::uint32_t b) const {
    const std::uint32_t a = nodes_[b].prev, c = nodes_[b].next;
    const Vec &pa = P(a), &pb = P(b), &pc = P(c);
    auto blocks = [&](std::uint32_t k, const Vec& q) {
      if (q == pa || q == pb || q == pc) return false;
      return TurnOrient(pa, pb, q) >= 0.0 && TurnOrient(pb, pc, q) >= 0.0 && TurnOrient(pc, pa, q) >= 0.0 &&
             TurnOrient(P(nodes_[k].prev), q, P(nodes_[k].next)) <= 0.0;
    };
    if (cell_start_.empty()) {
      for (std::uint32_t k = nodes_[c].next; k != a; k = nodes_[k].next)
        if (blocks(k, P(k))) return false;
      return true;
    }
    const Vec lo = pa.cwiseMin(pb).cwiseMin(pc), hi = pa.cwiseMax(pb).cwiseMax(pc);
    const std::uint32_t u0 = CellX(lo.x()), u1 = CellX(hi.x()), v0 = CellY(lo.y()), v1 = CellY(hi.y());
    for (std::uint32_t v = v0; v <= v1; ++v)
      for (std::uint32_t u = u0; u <= u1; ++u) {
        const std::size_t cell = static_cast<std::size_t>(v) * grid_w_ + u;
        for (std::uint32_t e = cell_start_[cell]; e < cell_start_[cell + 1]; ++e) {
          // A cell reaches beyond the triangle's box: outside it no point is in the triangle.
          const Vec& q = cell_points_[e];
          if (q.x() < lo.x() || q.x() > hi.x() || q.y() < lo.y() || q.y() > hi.y()) continue;
          const std::uint32_t k = cell_nodes_[e];
          if (alive_[k] && k != a && k != b && k != c && blocks(k, q)) return false;
        }
      }
    return true;
  }
  // Buckets the reflex (and collinear) vertices of the ring through `start` in a grid of about one
  // per cell. Only they can block an ear, and clipping never makes a vertex reflex (it only cuts
  // the angles of the clipped ear's neighbours), so the initial ones are all that is ever needed.
  void BuildGrid(std::uint32_t start, std::size_t count) {
    if (count < kGridMin) return;
    Vec lo = P(start), hi = lo;
    std::vector<std::uint32_t> ring_nodes;
    double perimeter = 0.0;  // L1 length of the ring
    std::uint32_t k = start;
    do {
      lo = lo.cwiseMin(P(k));
      hi = hi.cwiseMax(P(k));
      perimeter += (P(nodes_[k].next) - P(k)).cwiseAbs().sum();
      if (TurnOrient(P(nodes_[k].prev), P(k), P(nodes_[k].next)) <= 0.0) ring_nodes.push_back(k);
      k = nodes_[k].next;
    } while (k != start);
    const Vec size = (hi - lo).cwiseMax(Vec::Constant(1e-300));
    // The reflex vertices lie on the boundary, not over the box: cells of about the spacing of
    // reflex vertices along the ring hold about one each, at most kGridCellsPerVertex·count cells.
    const double reflex = std::max<double>(1.0, static_cast<double>(ring_nodes.size()));
    const double side = std::max(perimeter / (kGridSpacing * reflex),
                                 std::sqrt(size.x() * size.y() / (kGridCellsPerVertex * static_cast<double>(count))));
    grid_w_ = static_cast<std::uint32_t>(std::clamp(std::ceil(size.x() / side), 1.0, 1024.0));
    grid_h_ = static_cast<std::uint32_t>(std::clamp(std::ceil(size.y() / side), 1.0, 1024.0));
    grid_lo_ = lo;
    inv_cell_ = Vec(grid_w_ / size.x(), grid_h_ / size.y());
    cell_start_.assign(static_cast<std::size_t>(grid_w_) * grid_h_ + 1, 0);
    for (const std::uint32_t r : ring_nodes) ++cell_start_[Cell(P(r)) + 1];
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    cell_nodes_.resize(ring_nodes.size());
    cell_points_.resize(ring_nodes.size());
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (const std::uint32_t r : ring_nodes) {
      const std::uint32_t e = fill[Cell(P(r))]++;
      cell_nodes_[e] = r;
      cell_points_[e] = P(r);  // a node's vertex never changes: its position read without the lookups
    }
    alive_.assign(nodes_.size(), 1);
  }
  std::uint32_t CellX(double x) const {
    return static_cast<std::uint32_t>(std::clamp((x - grid_lo_.x()) * inv_cell_.x(), 0.0, grid_w_ - 1.0));
  }
  std::uint32_t CellY(double y) const {
    return static_cast<std::uint32_t>(std::clamp((y - grid_lo_.y()) * inv_cell_.y(), 0.0, grid_h_ - 1.0));
  }
  std::size_t Cell(const Vec& p) const { return static_cast<std::size_t>(CellY(p.y())) * grid_w_ + CellX(p.x()); }
    void Unlink(std::uint32_t k) {
    if (!alive_.empty()) alive_[k] = 0;
    nodes_[nodes_[k].prev].next = nodes_[k].next;
    nodes_[nodes_[k].next].prev = nodes_[k].prev;
  }
  // a (outer) → b (hole) ... hole ... → b2 → a2 → a's old next.
  void Split(std::uint32_t a, std::uint32_t b) {
    const auto a2 = static_cast<std::uint32_t>(nodes_.size());
    const std::uint32_t b2 = a2 + 1;
    nodes_.push_back({nodes_[a].vertex, kNone, kNone});
    nodes_.push_back({nodes_[b].vertex, kNone, kNone});
    copied_[nodes_[a].vertex] = copied_[nodes_[b].vertex] = 1;
    const std::uint32_t an = nodes_[a].next, bp = nodes_[b].prev;
    nodes_[a].next = b;
    nodes_[b].prev = a;
    nodes_[a2].next = an;
    nodes_[an].prev = a2;
    nodes_[b2].next = a2;
    nodes_[a2].prev = b2;
    nodes_[bp].next = b2;
    nodes_[b2].prev = bp;
  }

  static constexpr std::size_t kGridMin = 48;  // smaller rings: a linear scan is cheaper
  static constexpr double kGridSpacing = 1.0;        // reflex vertices per cell side along the ring
  static constexpr double kGridCellsPerVertex = 2.0;  // cap of the cell count per ring vertex

  const std::vector<Vec>& v_;
  std::vector<char> copied_;  // [vertex]: a bridge made a second node of it (Split)
  std::vector<Node> nodes_;
  // Reflex-vertex grid of the bridged ring (empty: linear scan).
  std::vector<std::uint32_t> cell_start_, cell_nodes_;
  std::vector<Vec> cell_points_;  // [entry]: the position of cell_nodes_[entry]
  std::vector<char> alive_;
  std::uint32_t grid_w_ = 0, grid_h_ = 0;
  Vec grid_lo_ = Vec::Zero(), inv_cell_ = Vec::Zero();
};

}  // namespace

std::vector<Eigen::Vector2d> FlattenVertices(const Polygon2& polygon) {
  std::vector<Eigen::Vector2d> v(polygon.outer);
  for (const Ring2& hole : polygon.holes) v.insert(v.end(), hole.begin(), hole.end());
  return v;
}

Triangulation Triangulate(const Polygon2& polygon) {
  Triangulation out;
  if (polygon.outer.size() < 3) return out;
  const std::vector<Eigen::Vector2d> v = FlattenVertices(polygon);
  Clipper clipper(v, polygon.holes.size());
  out.triangles.reserve(v.size() + 2 * polygon.holes.size());
  const std::uint32_t outer = clipper.AddRing(0, static_cast<std::uint32_t>(polygon.outer.size()));
  std::vector<std::uint32_t> hole_nodes;
  std::vector<double> hole_max_x;
  auto first = static_cast<std::uint32_t>(polygon.outer.size());
  for (const Ring2& hole : polygon.holes) {
    if (hole.size() < 3) return out;
    hole_nodes.push_back(clipper.AddRing(first, static_cast<std::uint32_t>(hole.size())));
    double mx = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& p : hole) mx = std::max(mx, p.x());
    hole_max_x.push_back(mx);
    first += static_cast<std::uint32_t>(hole.size());
  }
  std::vector<std::size_t> order(hole_nodes.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) { return hole_max_x[l] > hole_max_x[r]; });
  for (const std::size_t h : order)
    if (!clipper.Bridge(outer, hole_nodes[h])) return out;
  clipper.Clip(outer, v.size() + 2 * polygon.holes.size(), out);
  return out;
}

}  // namespace facet::polygon
