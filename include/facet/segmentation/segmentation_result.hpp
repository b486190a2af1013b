#pragma once
/// \file What every plane segmentation returns: the planes with their statistics, a label per
/// point, and a status that explains an empty result.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "facet/core/plane.hpp"
#include "facet/core/plane_accumulator.hpp"

namespace facet {

/// One extracted plane.
struct SegmentedPlane {
  Plane plane;  ///< n·p + d = 0, normal turned towards the sensor origin
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< [m]
  std::size_t point_count = 0;                         ///< points labelled with this plane
  double mse = 0.0;                                    ///< [m²] mean squared point-to-plane distance (λ1)
  /// In-plane principal axes (unit, ⟂ normal): axis_major along the largest spread.
  Eigen::Vector3d axis_minor = Eigen::Vector3d::UnitX();
  Eigen::Vector3d axis_major = Eigen::Vector3d::UnitY();
  /// Covariance of the plane parameters (α [rad], β [rad], d [m]), where the perturbed normal is
  /// normal + α·axis_minor + β·axis_major, from the residual variance σ² = N·mse/(N−3):
  /// Var α = σ²/(N λ2), Var β = σ²/(N λ3), Var d = σ²/N + (axis·c)² terms (first-order).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

enum class SegmentationStatus : std::uint8_t {
  kOk,             ///< ran normally (planes may still be empty: kNoPlaneFound is then set)
  kEmptyCloud,     ///< the cloud has no points
  kNoValidPoints,  ///< every point is NaN / infinite
  kTooFewPoints,   ///< at most θ valid points: no region can exceed θ
  kDegenerate,     ///< the valid points are identical or collinear: no plane is defined
  kNoPlaneFound,   ///< valid input, but no region of more than θ points
};
/// "ok", "empty_cloud", "no_valid_points", "too_few_points", "degenerate", "no_plane_found".
std::string ToString(SegmentationStatus status);

/// A point that also belongs to a second plane (plane intersections), see share options.
struct SharedPoint {
  std::uint32_t index = 0;     ///< point index in the cloud
  std::uint32_t plane_id = 0;  ///< 1-based id of the additional plane
};

struct SegmentationResult {
  std::vector<SegmentedPlane> planes;  ///< plane id k (1-based) is planes[k-1]; largest first
  std::vector<std::uint32_t> labels;   ///< one per cloud point: 0 = unexplained or invalid, else plane id
  std::vector<SharedPoint> shared;     ///< extra memberships (empty unless enabled)
  std::size_t unexplained_count = 0;   ///< valid points with label 0
  SegmentationStatus status = SegmentationStatus::kOk;
};

/// Statistics of a plane fitted to `moments` (≥ 3 non-collinear points), normal turned towards
/// `viewpoint`. Returns point_count = 0 when the moments define no plane.
SegmentedPlane DescribePlane(const PlaneAccumulator& moments, const Eigen::Vector3d& viewpoint);

}  // namespace facet
