#pragma once
/// \file The camera model of an organized cloud: the cloud's own intrinsics when they reproduce its
/// pixels, else a central projection fitted to the pixels by linear least squares. With a = x/z,
/// b = y/z, r² = a² + b² in the camera frame (x right, y down, z forward):
///   u = fx·a + gx·a·r² + hx·a·r⁴ + cx,   v = fy·b + gy·b·r² + hy·b·r⁴ + cy   [px],
/// a pinhole with Brown's radial k1, k2 per axis (gx = fx·k1, hx = fx·k2), linear in the
/// coefficients; a pinhole has g = h = 0. Used by the polygon outlines (rays through pixel corners)
/// and by projective ICP association (source points into the target's image), and with `robust` by
/// EstimatePinholeIntrinsics (a camera for PCD / ToF range images that carry none).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "facet/core/intrinsics.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"

namespace facet {

struct CameraFitConfig {
  /// Fit gx, hx, gy, hy (Brown's k1, k2 per axis); false: a pinhole (g = h = 0).
  bool radial = true;
  /// [px], > 0 (may be +inf): refuse a model whose RMS reprojection error is above this.
  double max_rms_px = 0.5;
  /// [px], > 0: refuse a model when one sample's u or v error is above this.
  double max_abs_px = std::numeric_limits<double>::infinity();
  /// About this many sample columns (step width / grid_columns); 0: every column.
  std::uint32_t grid_columns = 0;
  /// About this many sample rows (step height / grid_rows); 0: every row.
  std::uint32_t grid_rows = 0;
  /// Valid samples a fit needs, ≥ 5 with `radial` (4 unknowns per axis), else ≥ 3; given intrinsics
  /// are checked on any ≥ 1.
  std::size_t min_samples = 6;
  /// Try `cloud.intrinsics` first (same size, fx, fy ≠ 0), kept when they pass the limits.
  bool use_given = true;
  /// When the sensor frame fails and its rotation is not the identity, try the cloud's own axes.
  bool try_own_axes = true;
  /// Fit in the frame of `cloud.sensor_pose`; false: in the cloud's own frame (origin 0, its axes).
  bool use_sensor_pose = true;
  /// Trim outliers (a ToF camera's near-zero ranges): start from medians (f = median of Δu / Δa over
  /// horizontal sample neighbours, c = median of u − f·a; the same for v), then 3 rounds of least
  /// squares on the samples whose max(|du|, |dv|) under the previous model is within
  /// max(1 px, 3 × its median); refuse the model when a round keeps fewer than 90 % of the samples.
  /// The limits and rms_px, max_px then apply to the kept samples, and samples at z ≤ 0 are left out
  /// (not kBehindCamera). Given intrinsics are measured on the samples one such round keeps.
  bool robust = false;
};

/// Throws std::invalid_argument naming the field when a value is out of range.
void Validate(const CameraFitConfig& config);

enum class CameraFitStatus {
  kGiven,          ///< the cloud's own intrinsics reproduce its pixels within the limits
  kFitted,         ///< fitted to the pixels within the limits
  kNotOrganized,   ///< height ≤ 1 or points.size() ≠ width · height
  kTooFewSamples,  ///< no valid sample, or fewer than min_samples for a fit
  kBehindCamera,   ///< a valid sample at z ≤ 0 in the camera frame: not a forward-looking camera
  kSingular,       ///< the samples span no image area (normal equations singular, NaN coefficients)
  /// the model leaves more than max_rms_px RMS or max_abs_px at a sample; with `robust`, also: a
  /// round keeps fewer than 90 % of the samples
  kResidualTooLarge,
};
const char* ToString(CameraFitStatus status);

struct CameraFit {
  CameraFitStatus status = CameraFitStatus::kNotOrganized;
  /// width, height, fx, fy, cx, cy [px]; fx or fy < 0 for a mirrored image. With kGiven the
  /// cloud's own (k1, k2 possibly non-zero, also expressed in gx…hy); with kFitted k's are zero.
  CameraIntrinsics intrinsics;
  double gx = 0.0, hx = 0.0, gy = 0.0, hy = 0.0;  ///< [px] radial terms per axis (above)
  double rms_px = 0.0;      ///< RMS of the reprojection error over the samples, sqrt(mean(du² + dv²)) [px]
  double max_px = 0.0;      ///< largest |du| or |dv| over the samples [px]
  std::size_t samples = 0;  ///< valid samples used (with `robust`: those kept)
  std::size_t trimmed = 0;  ///< samples the robust rounds left out (0 without `robust`)
  /// The camera's pose in the cloud's frame: `sensor_pose`, or its origin with the cloud's axes
  /// when the fit succeeded only there (a VIEWPOINT whose rotation the points never had).
  Pose3 T_frame_camera;
  std::string reason;  ///< why not, when !ok() (the sensor frame's, when both frames failed)
  /// kGiven intrinsics with k3 or tangential terms: Project applies their full Brown model.
  bool full_brown = false;

  bool ok() const { return status == CameraFitStatus::kGiven || status == CameraFitStatus::kFitted; }
  /// The pixel (u, v) of `q` in the camera frame (z > 0).
  void Project(const Eigen::Vector3d& q, double& u, double& v) const {
    if (full_brown) return ProjectBrown(q, u, v);
    const double a = q.x() / q.z(), b = q.y() / q.z(), r2 = a * a + b * b;
    u = a * (intrinsics.fx + r2 * (gx + r2 * hx)) + intrinsics.cx;
    v = b * (intrinsics.fy + r2 * (gy + r2 * hy)) + intrinsics.cy;
  }

 private:
  void ProjectBrown(const Eigen::Vector3d& q, double& u, double& v) const;
};

/// The camera model of `cloud` (see the file comment), fitted in the frame of `sensor_pose`: the
/// cloud's intrinsics when `use_given` and they pass the limits (kGiven), else the fit (kFitted),
/// else a status with its reason. Data problems are statuses, never exceptions; throws only for an
/// invalid config. Cost: one pass over the samples to fit, one to measure the residuals (`robust`:
/// four passes and three fits, with a median of the residuals per round).
CameraFit FitCameraModel(const PointCloud& cloud, const CameraFitConfig& config = {});

}  // namespace facet
