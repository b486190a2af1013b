// Graham's scan, seed 000 algorithm 2.
#include "facet/polygon/convex_hull.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace facet::polygon {
namespace {
double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
}  // namespace

ConvexHullResult GrahamScan(const std::vector<Eigen::Vector2d>& points) {
  ConvexHullResult result;
  std::vector<Eigen::Vector2d> q;
  q.reserve(points.size());
  for (const Eigen::Vector2d& p : points)
    if (std::isfinite(p.x()) && std::isfinite(p.y())) q.push_back(p);
  // Line 1: p0 = minimum y, leftmost on ties.
  const auto p0_it = std::min_element(q.begin(), q.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.y() < b.y() || (a.y() == b.y() && a.x() < b.x());
  });
  if (q.size() < 3) {
    result.status = HullStatus::kTooFewPoints;
    return result;
  }
  const Eigen::Vector2d p0 = *p0_it;
  // Akl–Toussaint: points strictly inside the octagon of the extremes in x, y, x ± y cannot be
  // hull vertices; dropping them first leaves Graham's scan the same hull at a fraction of the cost.
  if (q.size() > 64) {
    std::array<std::size_t, 8> ext{};
    const std::array<Eigen::Vector2d, 8> dirs{Eigen::Vector2d(1, 0), {1, 1}, {0, 1}, {-1, 1},
                                              {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
    for (std::size_t d = 0; d < 8; ++d)
      for (std::size_t i = 1; i < q.size(); ++i)
        if (q[i].dot(dirs[d]) > q[ext[d]].dot(dirs[d])) ext[d] = i;
    Ring2 oct;
    for (const std::size_t e : ext)
      if (oct.empty() || (q[e] != oct.back() && q[e] != oct.front())) oct.push_back(q[e]);
    if (oct.size() >= 3 && SignedArea(oct) > 0.0) {
      std::vector<Eigen::Vector2d> kept;
      for (const Eigen::Vector2d& p : q) {
        bool inside = true;
        for (std::size_t k = 0; k < oct.size() && inside; ++k) inside = Cross(oct[k], oct[(k + 1) % oct.size()], p) > 0.0;
        if (!inside) kept.push_back(p);
      }
      if (std::find(kept.begin(), kept.end(), p0) == kept.end()) kept.push_back(p0);
      q = std::move(kept);
      std::iter_swap(q.begin(), std::find(q.begin(), q.end(), p0));
    } else {
      std::iter_swap(q.begin(), p0_it);
    }
  } else {
    std::iter_swap(q.begin(), p0_it);
  }
  if (q.size() < 3) {
    result.status = HullStatus::kCollinear;
    return result;
  }
  // Line 2: the rest sorted by polar angle counter-clockwise around p0 (by the cross product, no
  // trigonometry); equal angles: nearer first, so that only the farthest survives below.
  std::sort(q.begin() + 1, q.end(), [&p0](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double c = Cross(p0, a, b);
    if (c != 0.0) return c > 0.0;
    return (a - p0).squaredNorm() < (b - p0).squaredNorm();
  });
  std::vector<Eigen::Vector2d> sorted{p0};
  for (std::size_t i = 1; i < q.size(); ++i) {
    if (q[i] == p0) continue;  // duplicates of p0
    if (sorted.size() > 1 && Cross(p0, sorted.back(), q[i]) == 0.0)
      sorted.back() = q[i];  // same angle: keep the farthest
    else
      sorted.push_back(q[i]);
  }
  if (sorted.size() < 3) {
    result.status = sorted.size() == 2 ? HullStatus::kCollinear : HullStatus::kTooFewPoints;
    return result;
  }
  // Lines 3–11: the stack; pop while next-to-top, top, p_i make a non-left turn.
  Ring2& stack = result.hull;
  stack.push_back(sorted[0]);
  stack.push_back(sorted[1]);
  for (std::size_t i = 2; i < sorted.size(); ++i) {
    while (stack.size() >= 2 && Cross(stack[stack.size() - 2], stack.back(), sorted[i]) <= 0.0) stack.pop_back();
    stack.push_back(sorted[i]);
  }
  if (stack.size() < 3 || SignedArea(stack) <= 0.0) {
    result.hull.clear();
    result.status = HullStatus::kCollinear;
  }
  return result;
}

}  // namespace facet::polygon
