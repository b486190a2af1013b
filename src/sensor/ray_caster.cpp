#include "facet/sensor/ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "intersect.hpp"

namespace facet::sensor {
namespace {

using detail::IntersectBox;
using detail::IntersectCylinder;
using detail::IntersectPolygon;
using detail::IntersectSphere;

constexpr std::uint32_t kLeafSize = 4;
constexpr double kMargin_m = 1e-7;  // bounds inflation [m]

Eigen::AlignedBox3d PolygonBounds(const Polygon& p) {
  Eigen::AlignedBox3d b;
  for (const auto& uv : p.outer) b.extend(p.ToWorld(uv));
  return b;
}

Eigen::AlignedBox3d BoxBounds(const Box& box) {
  Eigen::AlignedBox3d b;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d local((corner & 1) ? box.half_extents.x() : -box.half_extents.x(),
                                (corner & 2) ? box.half_extents.y() : -box.half_extents.y(),
                                (corner & 4) ? box.half_extents.z() : -box.half_extents.z());
    b.extend(box.T_world_box * local);
  }
  return b;
}

Eigen::AlignedBox3d CylinderBounds(const Cylinder& c) {
  Eigen::AlignedBox3d b(c.base.cwiseMin(c.top), c.base.cwiseMax(c.top));
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(c.radius_m);
  return Eigen::AlignedBox3d(b.min() - r, b.max() + r);
}

/// Slab test: true when the ray enters the box before t_max and leaves it after t_min.
bool RayHitsBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& o, const Eigen::Vector3d& inv_d,
                double t_min, double t_max) {
  for (int k = 0; k < 3; ++k) {
    if (std::isinf(inv_d[k])) {
      if (o[k] < box.min()[k] || o[k] > box.max()[k]) return false;
      continue;
    }
    double t0 = (box.min()[k] - o[k]) * inv_d[k];
    double t1 = (box.max()[k] - o[k]) * inv_d[k];
    if (t0 > t1) std::swap(t0, t1);
    t_min = std::max(t_min, t0);
    t_max = std::min(t_max, t1);
    if (t_min > t_max) return false;
  }
  return true;
}

}  // namespace

RayCaster::RayCaster(Scene scene) : scene_(std::move(scene)) {
  Validate(scene_);
  std::vector<Eigen::AlignedBox3d> boxes;
  boxes.reserve(scene_.size());
  for (std::uint32_t i = 0; i < scene_.polygons.size(); ++i) {
    const Polygon& p = scene_.polygons[i];
    Eigen::AlignedBox2d uv;
    for (const auto& q : p.outer) uv.extend(q);
    const Eigen::Vector2d margin = Eigen::Vector2d::Constant(kMargin_m);
    polygon_cache_.push_back(
        {p.Normal().normalized(), Eigen::AlignedBox2d(uv.min() - margin, uv.max() + margin)});
    refs_.push_back({Kind::kPolygon, i});
    boxes.push_back(PolygonBounds(p));
  }
  for (std::uint32_t i = 0; i < scene_.boxes.size(); ++i) {
    refs_.push_back({Kind::kBox, i});
    boxes.push_back(BoxBounds(scene_.boxes[i]));
  }
  for (std::uint32_t i = 0; i < scene_.cylinders.size(); ++i) {
    refs_.push_back({Kind::kCylinder, i});
    boxes.push_back(CylinderBounds(scene_.cylinders[i]));
  }
  for (std::uint32_t i = 0; i < scene_.spheres.size(); ++i) {
    const Sphere& s = scene_.spheres[i];
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(s.radius_m);
    refs_.push_back({Kind::kSphere, i});
    boxes.push_back(Eigen::AlignedBox3d(s.center - r, s.center + r));
  }
  // Inflated bounds: flat polygons have zero-thickness boxes that rounding must not cull.
  for (auto& b : boxes) b = Eigen::AlignedBox3d(b.min().array() - kMargin_m, b.max().array() + kMargin_m);
  if (refs_.empty()) return;
  std::vector<std::uint32_t> order(refs_.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  nodes_.reserve(2 * refs_.size());
  nodes_.emplace_back();
  Build(0, 0, static_cast<std::uint32_t>(order.size()), boxes, order);
  std::vector<Ref> sorted;
  sorted.reserve(refs_.size());
  for (std::uint32_t i : order) sorted.push_back(refs_[i]);
  refs_ = std::move(sorted);
}

// Fills node `node_index` for refs order[begin, end) and recurses; the two children of an inner
// node are adjacent (right = left + 1).
void RayCaster::Build(std::uint32_t node_index, std::uint32_t begin, std::uint32_t end,
                      const std::vector<Eigen::AlignedBox3d>& boxes, std::vector<std::uint32_t>& order) {
  Eigen::AlignedBox3d bounds;
  Eigen::AlignedBox3d centroids;
  for (std::uint32_t i = begin; i < end; ++i) {
    bounds.extend(boxes[order[i]]);
    centroids.extend(boxes[order[i]].center());
  }
  nodes_[node_index].bounds = bounds;
  if (end - begin <= kLeafSize) {
    nodes_[node_index].first = begin;
    nodes_[node_index].count = end - begin;
    return;
  }
  Eigen::Index axis = 0;
  centroids.sizes().maxCoeff(&axis);
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&boxes, axis](std::uint32_t a, std::uint32_t b) {
                     return boxes[a].center()[axis] < boxes[b].center()[axis];
                   });
  const auto left = static_cast<std::uint32_t>(nodes_.size());
  nodes_[node_index].first = left;
  nodes_[node_index].count = 0;
  nodes_.emplace_back();
  nodes_.emplace_back();
  Build(left, begin, mid, boxes, order);
  Build(left + 1, mid, end, boxes, order);
}

bool RayCaster::IntersectRef(const Ref& ref, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                             double& t_best, Hit& hit) const {
  switch (ref.kind) {
    case Kind::kPolygon:
      return IntersectPolygon(scene_.polygons[ref.index], polygon_cache_[ref.index].normal,
                              polygon_cache_[ref.index].bounds_uv, o, d, t_min, t_best, hit);
    case Kind::kBox:
      return IntersectBox(scene_.boxes[ref.index], o, d, t_min, t_best, hit);
    case Kind::kCylinder:
      return IntersectCylinder(scene_.cylinders[ref.index], o, d, t_min, t_best, hit);
    case Kind::kSphere:
      return IntersectSphere(scene_.spheres[ref.index], o, d, t_min, t_best, hit);
  }
  return false;
}

Hit RayCaster::Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double min_range_m,
                    double max_range_m) const {
  Hit hit;
  const double norm = direction.norm();
  if (!(norm > 0.0) || !std::isfinite(norm) || nodes_.empty()) return hit;
  const Eigen::Vector3d d = direction / norm;
  const Eigen::Vector3d inv_d = d.cwiseInverse();
  double t_best = max_range_m;
  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!RayHitsBox(node.bounds, origin, inv_d, min_range_m, t_best)) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
        IntersectRef(refs_[i], origin, d, min_range_m, t_best, hit);
    } else {
      stack[top++] = node.first;
      stack[top++] = node.first + 1;
    }
  }
  if (hit.hit) {
    hit.range_m = t_best;
    hit.point = origin + t_best * d;
    if (hit.normal.dot(d) > 0.0) hit.normal = -hit.normal;
  }
  return hit;
}

}  // namespace facet::sensor
