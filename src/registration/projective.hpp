#pragma once
// Private to the registration module: IcpTargetSearch::kProjective's target, an organized cloud
// seen as a central pinhole image (KinectFusion's projective data association, Newcombe et al.
// 2011 §3.5). A source point is projected into the target's image with a pinhole fitted to the
// target's own pixels; its partner is the nearest valid pixel of a 3×3 window there, with the
// plane (centroid, normal) of a patch of about normal_neighbors pixels a reduction voxel apart
// (√k × √k), of those within its half-diagonal in 3D (computed on first use, cached).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "facet/core/plane_accumulator.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::registration::detail {

/// A central projection with radial distortion in the cloud's sensor frame (u = column, v = row):
/// u = fx·a + gx·a·r² + hx·a·r⁴ + cx, v = fy·b + gy·b·r² + hy·b·r⁴ + cy, a = x/z, b = y/z,
/// r² = a² + b² (Brown's k1, k2 as gx = fx·k1, hx = fx·k2, fitted per axis) [px]. A pinhole has
/// g = h = 0. The SR4000's points fit a pinhole to 5.7–6.0 px RMS, this model to 1.3–1.5 px.
struct Pinhole {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double gx = 0.0, hx = 0.0, gy = 0.0, hy = 0.0;
  double rms_px = 0.0;  ///< RMS of the fit's residuals over the valid pixels [px]
  /// The pixel (u, v) of `q` (sensor frame, z > 0).
  void Project(const Eigen::Vector3d& q, double& u, double& v) const {
    const double a = q.x() / q.z(), b = q.y() / q.z(), r2 = a * a + b * b;
    u = a * (fx + r2 * (gx + r2 * hx)) + cx;
    v = b * (fy + r2 * (gy + r2 * hy)) + cy;
  }
};

/// IcpTargetSearch::kProjective refuses a target whose pinhole fit leaves more than this RMS
/// residual [px]: half a pixel, the rounding error of the projection itself; beyond it the
/// projected pixel is not the one the point was seen in, and the 3×3 window no longer covers it.
inline constexpr double kMaxPinholeRmsPx = 0.5;

struct PinholeFit {
  bool ok = false;
  Pinhole pinhole;
  Pose3 T_camera_frame;  ///< the cloud's frame into the frame of the fit (the sensor's, or identity)
  std::string reason;  ///< why not, when !ok
};
/// Least squares on the valid pixels (two 4×4 normal equations). Not ok: the cloud is not
/// organized, has fewer than 6 valid pixels, a pixel at z <= 0 in its sensor frame, a singular fit,
/// or rms_px > kMaxPinholeRmsPx.
/// Fitted in the sensor frame (`sensor_pose`); when that fails and the pose is not the identity,
/// in the cloud's own frame (a VIEWPOINT that is not the camera's), the sensor frame's reason kept
/// when both fail.
PinholeFit FitPinhole(const PointCloud& cloud);

/// A pixel patch's plane: its unit normal (NaN: none, fewer than 6 valid pixels or collinear
/// ones). The pair's point is the pixel's own, so the patch's centroid is not kept.
struct PixelPlane {
  Eigen::Vector3f normal = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
};

/// Not thread-safe: Plane() fills a per-pixel cache on first use (one AlignIcp call owns it).
class ProjectiveTarget {
 public:
  /// `patch_m` [m] > 0: a patch's samples lie this far apart at each pixel's depth, √k × √k of them
  /// (k = `neighbors`, odd side): the kd-tree search's k-NN normals on the cloud reduced to that voxel.
  ProjectiveTarget(const PointCloud& target, const PinholeFit& fit, double patch_m, std::size_t neighbors);

  /// The valid pixel nearest to `pw` (target frame) among the 3×3 around its projection, within
  /// sqrt(limit_sq); -1 when none (behind the camera, outside the image, all invalid or too far).
  std::ptrdiff_t Nearest(const Eigen::Vector3d& pw, double limit_sq, double& distance_sq) const;
  /// The plane of pixel `index`'s patch (cached).
  const PixelPlane& Plane(std::size_t index) const;
  const Pinhole& pinhole() const { return pinhole_; }
  Eigen::Vector3d Point(std::size_t index) const { return cloud_.points[index].cast<double>(); }

 private:
  const PointCloud& cloud_;
  Pinhole pinhole_;
  Eigen::Matrix3d R_sensor_frame_;  ///< frame → sensor
  Eigen::Vector3d t_sensor_frame_;
  double focal_px_ = 0.0;    ///< (|fx| + |fy|) / 2 [px]
  double voxel_px_m_ = 0.0;  ///< patch_m · focal_px_: a patch's sample step is this / z [px·m]
  int side_ = 5;             ///< samples per patch side: the odd number at or above √neighbors
  int width_ = 0, height_ = 0;
  mutable std::vector<PixelPlane> planes_;
  mutable std::vector<std::uint8_t> done_;
};

}  // namespace facet::registration::detail
