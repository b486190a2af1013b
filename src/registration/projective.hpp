#pragma once
// Private to the registration module: IcpTargetSearch::kProjective's target, an organized cloud
// seen as a central pinhole image (KinectFusion's projective data association, Newcombe et al.
// 2011 §3.5). A source point is projected into the target's image with a pinhole fitted to the
// target's own pixels; its partner is the nearest valid pixel of a 3×3 window there, with the
// plane (centroid, normal) of a pixel patch about √normal_neighbors reduction voxels wide, of the
// patch's pixels within its half-diagonal in 3D (computed on first use, cached).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::registration::detail {

/// u = fx·x/z + cx, v = fy·y/z + cy in the cloud's sensor frame (u = column, v = row) [px].
struct Pinhole {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double rms_px = 0.0;  ///< RMS of the fit's residuals over the valid pixels [px]
};

/// IcpTargetSearch::kProjective refuses a target whose pinhole fit leaves more than this RMS
/// residual [px]: half a pixel, the rounding error of the projection itself; beyond it the
/// projected pixel is not the one the point was seen in, and the 3×3 window no longer covers it.
inline constexpr double kMaxPinholeRmsPx = 0.5;

struct PinholeFit {
  bool ok = false;
  Pinhole pinhole;
  std::string reason;  ///< why not, when !ok
};
/// Least squares on the valid pixels (two 2×2 normal equations). Not ok: the cloud is not
/// organized, has fewer than 6 valid pixels, a pixel at z <= 0 in its sensor frame, a singular fit,
/// or rms_px > kMaxPinholeRmsPx.
PinholeFit FitPinhole(const PointCloud& cloud);

/// A pixel patch's plane: centroid (target frame) and unit normal (NaN: none, fewer than 6 valid
/// pixels or collinear ones).
struct PixelPlane {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
};

/// Zeroth, first and second moments of a patch's pixels, offset by its centre pixel.
struct PixelMoments {
  double n = 0.0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  double xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0;
};

/// Not thread-safe: Plane() fills a per-pixel cache on first use (one AlignIcp call owns it).
class ProjectiveTarget {
 public:
  /// `patch_m` [m] > 0: the patch spans about √k of these at each pixel's depth (k = `neighbors`),
  /// the extent of the kd-tree search's k-NN normals on the cloud reduced to that voxel.
  ProjectiveTarget(const PointCloud& target, const Pinhole& pinhole, double patch_m, std::size_t neighbors);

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
  double patch_px_m_ = 0.0;  ///< 0.5·√k·patch_m·f: a patch's half-width is this / z [px·m]
  int width_ = 0, height_ = 0;
  mutable std::vector<PixelPlane> planes_;
  mutable std::vector<std::uint8_t> done_;
};

}  // namespace facet::registration::detail
