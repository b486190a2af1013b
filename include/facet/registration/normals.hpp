#pragma once
/// \file Surface normals from the k nearest neighbours (the least-variance direction of their
/// covariance), turned towards the cloud's sensor origin.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/search/kd_tree.hpp"

namespace facet::registration {

struct NormalEstimate {
  std::vector<Eigen::Vector3f> normals;  ///< one per point; NaN where undefined (invalid point, < 3 neighbours, collinear)
  /// λ1 / (λ1 + λ2 + λ3) of each neighbourhood [-] (0: flat), NaN where the normal is undefined.
  std::vector<float> curvature;
};

/// k in 3..64 (std::invalid_argument otherwise). `tree` must index `cloud`.
NormalEstimate EstimateNormals(const PointCloud& cloud, const search::KdTree& tree, std::size_t k);

}  // namespace facet::registration
