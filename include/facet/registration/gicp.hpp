#pragma once
/// \file Generalized ICP (Segal, Haehnel & Thrun, "Generalized-ICP", RSS 2009): plane-to-plane
/// matching. Each point carries a covariance from its k nearest neighbours, regularised to the
/// shape of a plane, and a pair (p, q) costs dᵀ (C_q + R C_p Rᵀ)⁻¹ d with d = T·p − q (eq. 2).
/// The registration itself is `AlignIcp` with `IcpMetric::kPlaneToPlane` (icp.hpp): the same
/// reduction, kd-tree partners, distance limits, kernels, statuses and symmetry check as the
/// other metrics; this header holds its building block.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/search/kd_tree.hpp"

namespace facet::registration {

struct PlaneCovariances {
  /// One per point, in the cloud's frame: V · diag(ε, 1, 1) · Vᵀ, V the eigenvectors of the k
  /// nearest neighbours' covariance, smallest eigenvalue first (Segal et al. §III.B: the
  /// "plane-to-plane" covariance, unit variance along the surface, ε across it) [m² up to scale].
  /// NaN where undefined: an invalid point, fewer than 3 neighbours, or collinear neighbours.
  std::vector<Eigen::Matrix3d> covariances;
  std::vector<Eigen::Vector3f> normals;  ///< V's first column (the surface normal), NaN where undefined
};

/// k in 3..64 and ε in (0, 1) (std::invalid_argument naming the parameter otherwise).
/// `tree` must index `cloud`.
PlaneCovariances EstimatePlaneCovariances(const PointCloud& cloud, const search::KdTree& tree, std::size_t k,
                                          double epsilon);

}  // namespace facet::registration
