#include <Eigen/Eigenvalues>
#include <cmath>

#include "detail/neighborhoods.hpp"
#include "facet/search/kd_tree.hpp"
#include "facet/search/neighbor_table.hpp"

namespace facet::detail {

double LowestEigenvalue(const PlaneAccumulator& moments) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(moments.Covariance(), Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(0));
}

std::vector<std::uint32_t> NeighborTable(const PointCloud& cloud, std::size_t k, float radius) {
  static_assert(kNoNeighbor == search::kNoNeighbor);
  if (std::isfinite(radius)) {  // the sorted voxel grid; the same sets as the kd-tree below
    search::NeighborTableConfig config;
    config.k = k;
    config.radius_m = radius;
    return search::KNearestWithinRadius(cloud, config).neighbors;
  }
  std::vector<std::uint32_t> table(cloud.size() * k, kNoNeighbor);
  const search::KdTree tree(cloud);
  std::vector<search::Neighbor> found;
  const float r2 = radius * radius;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    tree.Nearest(cloud.points[i], k + 1, found);
    std::size_t t = 0;
    for (const auto& nb : found) {
      if (nb.index == i) continue;
      if (t == k || !(nb.squared_distance < r2)) break;
      table[i * k + t++] = nb.index;
    }
  }
  return table;
}

}  // namespace facet::detail
