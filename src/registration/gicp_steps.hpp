#pragma once
/// \file The iterations of generalized ICP (IcpMetric::kPlaneToPlane), private to the module:
/// AlignIcp (icp.cpp) reduces the clouds, calls IterateGicp and classifies its outcome as for the
/// other metrics. Segal, Haehnel & Thrun 2009, eq. 2; a Gauss–Newton step on SE(3) per iteration.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"
#include "facet/registration/gicp.hpp"
#include "facet/registration/icp.hpp"
#include "facet/search/kd_tree.hpp"

namespace facet::registration::detail {

/// A cloud as GICP uses it: its (reduced) points, their kd-tree and plane covariances.
struct GicpCloud {
  PointCloud points;
  std::unique_ptr<search::KdTree> tree;
  PlaneCovariances planes;
};
/// Covariances from config.normal_neighbors nearest, shape config.gicp_epsilon.
GicpCloud MakeGicpCloud(const std::vector<Eigen::Vector3d>& points, const IcpConfig& config);

/// One pair of the last iteration (what AlignIcp's tests of the outcome need).
struct GicpPair {
  Eigen::Vector3d p;        ///< source point (source frame)
  Eigen::Vector3d p_world;  ///< T·p
  Eigen::Vector3d q;        ///< its partner, the nearest target point
  Eigen::Vector3f n;        ///< the target point's normal (the conditioning test)
  double distance = 0.0;    ///< |T·p − q| [m]
};

struct GicpOutcome {
  Pose3 T;
  std::vector<GicpPair> pairs;
  std::size_t iterations = 0, inliers = 0, active_points = 0;
  double overlap = 0.0;
  double rmse_m = 0.0;                 ///< RMS of the pairs' distances along the target normal [m]
  double limit_m = 0.0, spread = 0.0;  ///< last limit; 1.4826 · median pair distance [m]
  bool settled = false, lost = false;
};

/// The iterations from `initial`: partners the nearest target point within the (adaptive) limit,
/// both with a defined covariance; weights from config.kernel on the Mahalanobis residual.
GicpOutcome IterateGicp(const GicpCloud& target, const GicpCloud& source, const Pose3& initial,
                        const IcpConfig& config);

/// Adds one pair's Gauss–Newton terms for a left perturbation T ← exp(ξ)·T, ξ = (ω, v):
/// r = T·p − q, J = ∂r/∂ξ = [−[T·p]×, I], H += w Jᵀ M J, g += w Jᵀ M r (M the pair's
/// information matrix (C_q + R C_p Rᵀ)⁻¹, held fixed within the iteration). Returns rᵀ M r.
double AccumulateGicp(const Eigen::Vector3d& p_world, const Eigen::Vector3d& q, const Eigen::Matrix3d& M,
                      double w, Eigen::Matrix<double, 6, 6>& H, Eigen::Matrix<double, 6, 1>& g);

}  // namespace facet::registration::detail
