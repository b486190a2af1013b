#pragma once
// Private to the registration module: IcpTargetSearch::kProjective's target, an organized cloud
// seen as a central pinhole image (KinectFusion's projective data association, Newcombe et al.
// 2011 §3.5). A source point is projected into the target's image with a pinhole fitted to the
// target's own pixels; its partner is the nearest valid pixel of a 3×3 window there, with the
// plane (centroid, normal) of a patch of about normal_neighbors pixels a reduction voxel apart
// (√k × √k), of those within its half-diagonal in 3D (computed on first use, cached).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "facet/core/camera_fit.hpp"
#include "facet/core/plane_accumulator.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::registration::detail {

/// IcpTargetSearch::kProjective refuses a target whose camera model (facet::FitCameraModel: its
/// own intrinsics, else a pinhole with Brown's k1, k2 per axis fitted to its pixels) leaves more than
/// this RMS residual [px]: half a pixel, the rounding error of the projection itself; beyond it the
/// projected pixel is not the one the point was seen in, and the 3×3 window no longer covers it.
/// The SR4000's points fit a pinhole to 5.7–6.0 px RMS, the radial model to 1.3–1.5 px.
inline constexpr double kMaxPinholeRmsPx = 0.5;

/// The grid on which a target's own intrinsics are checked [samples per row, per column]: an RMS
/// over n ≈ 4800 samples has a relative standard error of 1/√(2n) ≈ 1 %, so the 0.5 px limit
/// decides as on every pixel except within about 1 % of it.
inline constexpr std::uint32_t kGivenCheckColumns = 80;
inline constexpr std::uint32_t kGivenCheckRows = 60;

/// The target's camera model as kProjective uses it: the cloud's own intrinsics when they reproduce
/// the kGivenCheckColumns × kGivenCheckRows grid of its pixels within kMaxPinholeRmsPx RMS; else
/// FitCameraModel with the radial terms on every pixel, at most kMaxPinholeRmsPx RMS.
CameraFit FitTargetCamera(const PointCloud& cloud);

/// std::lround(x) for finite |x| < 2³¹ (the same integer, halves away from zero), inline: the
/// library call was 5 % of the simulated Kinect pair's instructions (3 a source point and iteration).
inline int RoundToPixel(double x) {
  const int t = static_cast<int>(x);  // toward zero; x − t is exact (a double's fraction)
  const double d = x - t;
  return d >= 0.5 ? t + 1 : d <= -0.5 ? t - 1 : t;
}

/// A per-pixel ray table of a target whose camera model does not reach kMaxPinholeRmsPx (the
/// SR4000: 1.3–1.5 px RMS): for each pixel the offset [px] from the model's projection of the
/// pixel's own point to the pixel itself, so that model(q) + offset(at model(q)) is the pixel whose
/// ray passes nearest q — the lens's residual field, looked up twice (the second time at the
/// corrected pixel). A lens's residual field is smooth: an offset more than
/// kRayTableOutlierPx from the median of its 3×3 neighbours' is a garbage point's (a near-zero
/// range, a flying pixel) and is replaced, as invalid pixels are, by the nearest kept one.
struct RayTable {
  bool ok = false;
  std::vector<Eigen::Vector2f> offset;  ///< [px] per pixel (u, v), row-major; empty when !ok
  float reach_px = 0.0f;                ///< the largest |offset| component [px]
  double p90_px =
      0.0;  ///< 90th percentile over the valid pixels of |own point's corrected pixel − pixel| [px]
  std::size_t replaced = 0;  ///< valid pixels whose offset was replaced as inconsistent
  std::string reason;        ///< why not, when !ok
  /// Adds the offsets at (u, v), then at the corrected pixel, to the model's pixel (u, v); the
  /// lookups clamped into the width × height image. (u, v) finite and within reach_px + 2 of it.
  void Correct(int width, int height, double& u, double& v) const {
    auto at = [&](double x, double y) -> const Eigen::Vector2f& {
      const int cu = std::clamp(RoundToPixel(x), 0, width - 1);
      const int cv = std::clamp(RoundToPixel(y), 0, height - 1);
      return offset[static_cast<std::size_t>(cv) * static_cast<std::size_t>(width) + cu];
    };
    const Eigen::Vector2f& first = at(u, v);
    const Eigen::Vector2f& second = at(u + first.x(), v + first.y());
    u += second.x();
    v += second.y();
  }
};
/// [px]: an offset this far from its neighbours' median is not the lens's (one pixel: twice the
/// 3×3 window's half-pixel rounding tolerance).
inline constexpr double kRayTableOutlierPx = 1.0;
/// The table of `target` over `camera` (any status with coefficients: kFitted or kResidualTooLarge);
/// ok when 90 % of the valid pixels' own points land within kMaxPinholeRmsPx of their pixel.
RayTable BuildRayTable(const PointCloud& target, const CameraFit& camera);

/// A pixel patch's plane: its unit normal (NaN: none, fewer than 6 valid pixels or collinear
/// ones). The pair's point is the pixel's own, so the patch's centroid is not kept.
struct PixelPlane {
  Eigen::Vector3f normal = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  /// The patch's RMS distance to its plane (√λ1) exceeds half the pixel's footprint (depth / focal):
  /// the depth noise, not the sampling, decides which of the 3×3 pixels is nearest in 3D.
  bool noisy = false;
};

/// A patch's sample spacing on a surface seen obliquely, at most this multiple of the fronto-parallel
/// spacing [-]: 1 / cos 75° (surfaces seen at up to 75° from their normal). It bounds the patch's
/// ball where both samples beside the centre lie across depth edges (a thin object in front).
inline constexpr double kMaxStretch = 3.8637;

/// Not thread-safe: Plane() fills a per-pixel cache on first use (one AlignIcp call owns it).
class ProjectiveTarget {
 public:
  /// `patch_m` [m] > 0: a patch's samples lie this far apart at each pixel's depth, √k × √k of them
  /// (k = `neighbors`, odd side): the kd-tree search's k-NN normals on the cloud reduced to that voxel.
  /// `table`: a ray table (BuildRayTable) when the camera model alone is not precise enough, else empty.
  ProjectiveTarget(const PointCloud& target, const CameraFit& fit, RayTable table, double patch_m,
                   std::size_t neighbors);

  /// `pw`'s partner (target frame), within sqrt(limit_sq): the pixel it projects to when that
  /// pixel's patch is noisy (PixelPlane::noisy), else the valid pixel nearest in 3D among the 3×3
  /// around the projection (also when the projected pixel is invalid, too far or has no plane);
  /// -1 when none (behind the camera, outside the image, all invalid or too far).
  ///
  /// Why not always the nearest in 3D: where the depth noise σ is larger than the pixels' spacing,
  /// the nearest of 9 noisy pixels is the one whose noise happens to bring it closest to `pw`, so
  /// the residual hardly depends on the pose and each step is a fraction of the error (the
  /// simulated Kinect pair, σ ≈ 4 cm at 5 m against 1 cm pixels: steps ×0.9 an iteration,
  /// converged at 89). The projected pixel is chosen by `pw`'s direction alone (as KinectFusion's
  /// projective association, Newcombe et al. 2011 §3.5): its noise is independent of the pose.
  std::ptrdiff_t Nearest(const Eigen::Vector3d& pw, double limit_sq, double& distance_sq) const;
  /// The plane of pixel `index`'s patch (cached). Inline: most calls find it cached (a Kinect call
  /// asks about 0.95 M times for 86 k planes), and the out-of-line function's frame cost 22
  /// instructions a call.
  const PixelPlane& Plane(std::size_t index) const {
    if (done_[index] == 0) ComputePlane(index);
    return planes_[index];
  }
  const CameraFit& camera() const { return camera_; }
  Eigen::Vector3d Point(std::size_t index) const { return cloud_.points[index].cast<double>(); }

 private:
  void ComputePlane(std::size_t index) const;  ///< fills planes_[index], sets done_[index]

  const PointCloud& cloud_;
  CameraFit camera_;
  RayTable table_;                  ///< ok: the model's pixel corrected by the table (twice)
  Eigen::Matrix3d R_camera_frame_;  ///< frame → camera: q = R·(p − origin)
  Eigen::Vector3d origin_;          ///< the camera's origin in the target's frame [m]
  double focal_px_ = 0.0;           ///< (|fx| + |fy|) / 2 [px]
  double voxel_px_m_ = 0.0;         ///< patch_m · focal_px_: a patch's sample step is this / z [px·m]
  int side_ = 5;                    ///< samples per patch side: the odd number at or above √neighbors
  int width_ = 0, height_ = 0;
  mutable std::vector<PixelPlane> planes_;
  mutable std::vector<std::uint8_t> done_;
};

}  // namespace facet::registration::detail
