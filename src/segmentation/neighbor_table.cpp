#include <Eigen/Eigenvalues>
#include <cmath>

#include "detail/neighborhoods.hpp"
#include "facet/search/neighbor_table.hpp"

namespace facet::detail {

double LowestEigenvalue(const PlaneAccumulator& moments) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(moments.Covariance(), Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(0));
}

std::vector<std::uint32_t> NeighborTable(const PointCloud& cloud, std::size_t k, float radius) {
  static_assert(kNoNeighbor == search::kNoNeighbor);
  if (std::isfinite(radius)) {  // the sorted voxel grid: the same sets as the kd-tree
    search::NeighborTableConfig config;
    config.k = k;
    config.radius_m = radius;
    return search::KNearestWithinRadius(cloud, config).neighbors;
  }
  return search::KNearestWithinRadiusKdTree(cloud, k, radius).neighbors;
}

}  // namespace facet::detail
