#include "facet/search/neighbor_table.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "detail/neighborhoods.hpp"

namespace facet::detail {

double LowestEigenvalue(const PlaneAccumulator& moments) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(moments.Covariance(), Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(0));
}

double LowestEigenvalue(const LocalMoments& m) {
  // PlaneAccumulator::Covariance: sum_sq / n − mean·meanᵀ with mean = sum / n, entry by entry.
  double s[3], ss[6];
  m.Sums(s, ss);
  const auto n = static_cast<double>(m.count());
  const double mx = s[0] / n, my = s[1] / n, mz = s[2] / n;
  Eigen::Matrix3d c;
  c(0, 0) = ss[0] / n - mx * mx;
  c(1, 1) = ss[1] / n - my * my;
  c(2, 2) = ss[2] / n - mz * mz;
  c(0, 1) = c(1, 0) = ss[3] / n - mx * my;
  c(1, 2) = c(2, 1) = ss[4] / n - my * mz;
  c(0, 2) = c(2, 0) = ss[5] / n - mx * mz;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(c, Eigen::EigenvaluesOnly);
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
