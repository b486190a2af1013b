#pragma once
/// \file Surface normals from the k nearest neighbours (the least-variance direction of their
/// covariance), turned towards the cloud's sensor origin.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "facet/core/plane_accumulator.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/search/kd_tree.hpp"

namespace facet::registration {

struct NormalEstimate {
  std::vector<Eigen::Vector3f> normals;  ///< one per point; NaN where undefined (invalid point, < 3 neighbours, collinear)
  /// λ1 / (λ1 + λ2 + λ3) of each neighbourhood [-] (0: flat), NaN where the normal is undefined.
  std::vector<float> curvature;
};

/// Calls fn(i, fit) for every valid point i whose k nearest neighbours in `tree` (which must index
/// `cloud`; at least 3 found) have a valid plane fit (the fit's origin is the point itself).
template <class Fn>
void ForEachLocalPlaneFit(const PointCloud& cloud, const search::KdTree& tree, std::size_t k, Fn&& fn) {
  std::vector<search::Neighbor> nn;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    tree.Nearest(cloud.points[i], k, nn);
    if (nn.size() < 3) continue;
    PlaneAccumulator m(cloud.points[i].cast<double>());
    for (const auto& q : nn) m.Add(cloud.points[q.index].cast<double>());
    const PlaneFit fit = m.Fit();
    if (fit.valid) fn(i, fit);
  }
}

/// k in 3..64 (std::invalid_argument otherwise). `tree` must index `cloud`.
NormalEstimate EstimateNormals(const PointCloud& cloud, const search::KdTree& tree, std::size_t k);

}  // namespace facet::registration
