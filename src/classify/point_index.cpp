#include "detail/point_index.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>

namespace facet::classify::detail {
namespace {

/// [points] at most per leaf (speed only; results do not depend on it): leaves are scanned without
/// branches, so larger leaves pay; on Oakland 32 took 3–6 % less CPU than 16 and 16 than 8, 4 more.
constexpr std::uint32_t kLeafSize = 32;

/// Squared distance from q to the box [lo, hi], summed as a point's distance is: rounding is
/// monotonic, so it never exceeds the float squared distance of a point inside the box. Without
/// branches (max), as the leaf scan: mispredicted branches, not instructions, cost most here.
float BoxDistance(const Eigen::Vector3f& q, const float* lo, const float* hi) {
  float d = 0.0f;
  for (int a = 0; a < 3; ++a) {
    const float t = std::max(std::max(lo[a] - q[a], q[a] - hi[a]), 0.0f);
    d += t * t;
  }
  return d;
}

}  // namespace

PointIndex::PointIndex(const PointCloud& cloud) {
  if (cloud.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("PointIndex: cloud has more than 2^32-1 points");
  points_.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.IsValid(i)) {
      const Eigen::Vector3f& p = cloud.points[i];
      points_.push_back(Point{{p.x(), p.y(), p.z()}, static_cast<std::uint32_t>(i)});
    }
  if (points_.empty()) return;
  nodes_.reserve(2 * (points_.size() / kLeafSize + 1));
  nodes_.emplace_back();
  Build(0, 0, static_cast<std::uint32_t>(points_.size()));
}

void PointIndex::Build(std::size_t node, std::uint32_t begin, std::uint32_t end) {
  float lo[3] = {points_[begin].c[0], points_[begin].c[1], points_[begin].c[2]};
  float hi[3] = {lo[0], lo[1], lo[2]};
  for (std::uint32_t i = begin + 1; i < end; ++i)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], points_[i].c[a]);
      hi[a] = std::max(hi[a], points_[i].c[a]);
    }
  Node& n = nodes_[node];
  std::copy(lo, lo + 3, n.lo);
  std::copy(hi, hi + 3, n.hi);
  n.begin = begin;
  n.end = end;
  if (end - begin <= kLeafSize) return;
  int axis = 0;  // the widest
  for (int a = 1; a < 3; ++a)
    if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(points_.begin() + begin, points_.begin() + mid, points_.begin() + end,
                   [axis](const Point& a, const Point& b) { return a.c[axis] < b.c[axis]; });
  const auto child = static_cast<std::uint32_t>(nodes_.size());
  n.child = child;  // n is not used after the vector grows
  nodes_.emplace_back();
  nodes_.emplace_back();
  Build(child, begin, mid);
  Build(child + 1, mid, end);
}

std::vector<std::uint32_t> PointIndex::LeafOrder() const {
  std::vector<std::uint32_t> order(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) order[i] = points_[i].index;
  return order;
}

void PointIndex::Nearest(const Eigen::Vector3f& q, std::size_t k, float max_squared,
                         std::vector<NeighborKey>& out) const {
  out.clear();
  if (points_.empty() || k == 0 || !q.allFinite() || !(max_squared >= 0.0f)) return;
  k = std::min(k, points_.size());
  const std::size_t full = 2 * k;
  // The buffer holds up to `full` + one leaf; a leaf's candidates are written unconditionally and
  // kept by advancing `size` (no branch per point).
  out.resize(full + kLeafSize);
  std::size_t size = 0;
  float bound = max_squared;  // candidates beyond it can no longer be among the k nearest
  bool bounded = false;       // bound <= the k-th nearest candidate's distance
  const auto cut = [&] {      // keep the k nearest of the buffer
    std::nth_element(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(k - 1),
                     out.begin() + static_cast<std::ptrdiff_t>(size));
    size = k;
    bound = KeySquared(out[k - 1]);
  };
  struct Pending {
    std::uint32_t node;
    float squared;
  };
  std::array<Pending, 128> stack;  // depth-first, at most one pending sibling per level
  std::size_t top = 0;
  stack[top++] = {0, BoxDistance(q, nodes_[0].lo, nodes_[0].hi)};
  while (top > 0) {
    const Pending p = stack[--top];
    if (p.squared > bound) continue;
    const Node& n = nodes_[p.node];
    if (n.child == 0) {
      for (std::uint32_t i = n.begin; i < n.end; ++i) {
        const Point& pt = points_[i];
        const float dx = q.x() - pt.c[0], dy = q.y() - pt.c[1], dz = q.z() - pt.c[2];
        float d = dx * dx;
        d += dy * dy;
        d += dz * dz;
        out[size] = (static_cast<NeighborKey>(std::bit_cast<std::uint32_t>(d)) << 32) | pt.index;
        size += d <= bound ? 1 : 0;
      }
      if (size >= full) {
        cut();
      } else if (!bounded && size >= k) {  // the first k bound the rest
        NeighborKey worst = 0;
        for (std::size_t i = 0; i < size; ++i) worst = std::max(worst, out[i]);
        bound = std::min(bound, KeySquared(worst));
        bounded = true;
      }
      continue;
    }
    const Node& a = nodes_[n.child];
    const Node& b = nodes_[n.child + 1];
    const float da = BoxDistance(q, a.lo, a.hi), db = BoxDistance(q, b.lo, b.hi);
    const bool a_first = da <= db;  // the nearer child is visited first (pushed last)
    const Pending near{a_first ? n.child : n.child + 1, a_first ? da : db};
    const Pending far{a_first ? n.child + 1 : n.child, a_first ? db : da};
    if (far.squared <= bound) stack[top++] = far;
    if (near.squared <= bound) stack[top++] = near;
  }
  if (size > k) cut();
  out.resize(size);
  std::sort(out.begin(), out.end());
}

}  // namespace facet::classify::detail
