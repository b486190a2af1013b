// Quadtree surfaces (quadtree.hpp).
#include "facet/polygon/quadtree.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace facet::polygon {
namespace {

struct Segment {
  Eigen::Vector2d a, b;
};

bool SegmentTouchesBox(const Segment& s, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  if (std::max(s.a.x(), s.b.x()) < lo.x() || std::min(s.a.x(), s.b.x()) > hi.x() ||
      std::max(s.a.y(), s.b.y()) < lo.y() || std::min(s.a.y(), s.b.y()) > hi.y())
    return false;
  auto inside = [&](const Eigen::Vector2d& p) { return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y(); };
  if (inside(s.a) || inside(s.b)) return true;
  const Eigen::Vector2d c[4] = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  for (int k = 0; k < 4; ++k)
    if (SegmentsIntersect(s.a, s.b, c[k], c[(k + 1) % 4])) return true;
  return false;
}

class Builder {
 public:
  Builder(const Polygon2& polygon, const QuadtreeConfig& config, QuadtreeSurface& out)
      : polygon_(polygon), config_(config), out_(out) {}

  void Cell(const Eigen::Vector2d& lo, double side, std::uint32_t depth, const std::vector<Segment>& parent_edges) {
    const Eigen::Vector2d hi = lo + Eigen::Vector2d::Constant(side);
    std::vector<Segment> edges;
    for (const Segment& s : parent_edges)
      if (SegmentTouchesBox(s, lo, hi)) edges.push_back(s);
    const Eigen::Vector2d centre = lo + Eigen::Vector2d::Constant(0.5 * side);
    if (edges.empty()) {
      if (PointInPolygon(polygon_, centre)) Emit(lo, side);
      return;
    }
    if (side * 0.5 < config_.min_cell_m || depth >= config_.max_depth) {
      if (PointInPolygon(polygon_, centre)) Emit(lo, side);
      return;
    }
    const double h = 0.5 * side;
    for (int k = 0; k < 4; ++k) Cell(lo + Eigen::Vector2d((k & 1) * h, (k >> 1) * h), h, depth + 1, edges);
  }

 private:
  void Emit(const Eigen::Vector2d& lo, double side) {
    const auto base = static_cast<std::uint32_t>(out_.vertices.size());
    out_.vertices.push_back(lo);
    out_.vertices.push_back(lo + Eigen::Vector2d(side, 0.0));
    out_.vertices.push_back(lo + Eigen::Vector2d(side, side));
    out_.vertices.push_back(lo + Eigen::Vector2d(0.0, side));
    out_.triangles.push_back({base, base + 1, base + 2});
    out_.triangles.push_back({base, base + 2, base + 3});
    ++out_.leaves;
    out_.area_m2 += side * side;
  }

  const Polygon2& polygon_;
  const QuadtreeConfig& config_;
  QuadtreeSurface& out_;
};

}  // namespace

void Validate(const QuadtreeConfig& c) {
  if (!(c.min_cell_m > 0.0) || !std::isfinite(c.min_cell_m))
    throw std::invalid_argument("QuadtreeConfig.min_cell_m = " + std::to_string(c.min_cell_m) + ": must be > 0");
  if (c.max_depth < 1 || c.max_depth > 24)
    throw std::invalid_argument("QuadtreeConfig.max_depth = " + std::to_string(c.max_depth) + ": must be in 1..24");
}

QuadtreeSurface BuildQuadtreeSurface(const Polygon2& polygon, const QuadtreeConfig& config) {
  Validate(config);
  QuadtreeSurface out;
  if (polygon.outer.size() < 3) return out;
  Eigen::Vector2d lo = polygon.outer[0], hi = polygon.outer[0];
  for (const Eigen::Vector2d& p : polygon.outer) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double side = (hi - lo).maxCoeff();
  if (!(side > 0.0) || !std::isfinite(side)) return out;
  std::vector<Segment> edges;
  auto add = [&](const Ring2& r) {
    for (std::size_t k = 0; k < r.size(); ++k) edges.push_back({r[k], r[(k + 1) % r.size()]});
  };
  add(polygon.outer);
  for (const Ring2& hole : polygon.holes) add(hole);
  Builder(polygon, config, out).Cell(lo, side, 0, edges);
  return out;
}

}  // namespace facet::polygon
