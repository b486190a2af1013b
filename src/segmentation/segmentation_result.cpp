#include "facet/segmentation/segmentation_result.hpp"

#include <cmath>

namespace facet {

std::string ToString(SegmentationStatus status) {
  switch (status) {
    case SegmentationStatus::kOk:
      return "ok";
    case SegmentationStatus::kEmptyCloud:
      return "empty_cloud";
    case SegmentationStatus::kNoValidPoints:
      return "no_valid_points";
    case SegmentationStatus::kTooFewPoints:
      return "too_few_points";
    case SegmentationStatus::kDegenerate:
      return "degenerate";
    case SegmentationStatus::kNoPlaneFound:
      return "no_plane_found";
  }
  return "unknown";
}

SegmentedPlane DescribePlane(const PlaneAccumulator& moments, const Eigen::Vector3d& viewpoint) {
  SegmentedPlane out;
  const PlaneFit fit = moments.Fit();
  if (!fit.valid) return out;
  out.plane = fit.plane.FacingViewpoint(viewpoint);
  out.centroid = fit.centroid;
  out.point_count = static_cast<std::size_t>(moments.count());
  out.mse = fit.mse;
  out.axis_minor = fit.eigenvectors.col(1);
  out.axis_major = fit.eigenvectors.col(2);
  // First-order covariance of (α, β, d): residual variance σ² spread over N points; the tilts are
  // constrained by the spread λ2, λ3 along the in-plane axes; d = −n·c couples to the tilts
  // through the centroid's lever arm.
  const double n = static_cast<double>(moments.count());
  const double sigma_sq = n > 3.0 ? fit.mse * n / (n - 3.0) : fit.mse;
  const double var_alpha = sigma_sq / (n * fit.eigenvalues(1));
  const double var_beta = sigma_sq / (n * fit.eigenvalues(2));
  const double arm_minor = out.axis_minor.dot(out.centroid);
  const double arm_major = out.axis_major.dot(out.centroid);
  Eigen::Matrix3d& c = out.covariance;
  c.setZero();
  c(0, 0) = var_alpha;
  c(1, 1) = var_beta;
  c(0, 2) = c(2, 0) = -arm_minor * var_alpha;
  c(1, 2) = c(2, 1) = -arm_major * var_beta;
  c(2, 2) = sigma_sq / n + arm_minor * arm_minor * var_alpha + arm_major * arm_major * var_beta;
  return out;
}

}  // namespace facet
