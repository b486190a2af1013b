#pragma once
// The brute-force oracle of the classify module's neighbour searches: every valid point's key
// (squared distance in the tree's float formula, then index; detail::NeighborKey) within a bound.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "../../src/classify/detail/neighbor_search.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::classify::testing {

/// Every valid point's key within `bound` [m²] of q, sorted (nearest first, ties by index).
inline std::vector<detail::NeighborKey> KeysWithin(const PointCloud& c, const Eigen::Vector3f& q, float bound) {
  std::vector<detail::NeighborKey> all;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!c.IsValid(i)) continue;
    const Eigen::Vector3f p = c.points[i];
    const float dx = q.x() - p.x(), dy = q.y() - p.y(), dz = q.z() - p.z();
    float d = dx * dx;
    d += dy * dy;
    d += dz * dz;
    if (d <= bound) all.push_back((static_cast<detail::NeighborKey>(std::bit_cast<std::uint32_t>(d)) << 32) | i);
  }
  std::sort(all.begin(), all.end());
  return all;
}

}  // namespace facet::classify::testing
