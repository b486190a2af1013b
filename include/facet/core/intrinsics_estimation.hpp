#pragma once
/// \file Recovering pinhole intrinsics from an organized cloud whose points came from a pinhole
/// camera (Kinect-class PCD files, ToF exports, simulated frames): every valid pixel (u, v) with
/// point (x, y, z) satisfies u = fx·x/z + cx and v = fy·y/z + cy. A thin wrapper of FitCameraModel
/// (camera_fit.hpp) with `robust` trimming, no radial terms, in the cloud's own frame, ignoring the
/// cloud's own intrinsics. Lens distortion is not estimated.
#include <optional>

#include "facet/core/intrinsics.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet {

struct PinholeEstimationConfig {
  /// [px] accept the fit only when the RMS reprojection error per axis is below this, > 0
  double max_rms_px = 0.05;
  std::size_t min_points = 100;  ///< valid points with z > 0 needed, ≥ 3
};

struct PinholeEstimate {
  CameraIntrinsics intrinsics;
  double rms_px = 0.0;     ///< RMS reprojection error of the fit per axis, sqrt(mean(du² + dv²) / 2) [px]
  std::size_t points = 0;  ///< points used (outliers of the projection left out, at most 10 %)
};

/// The intrinsics of an organized cloud, or nullopt when it is unorganized, has too few valid
/// points, is mirrored (fx or fy ≤ 0), or its points do not follow a pinhole projection within
/// max_rms_px (more than 10 % outliers included).
std::optional<PinholeEstimate> EstimatePinholeIntrinsics(const PointCloud& cloud,
                                                         const PinholeEstimationConfig& config = {});

}  // namespace facet
