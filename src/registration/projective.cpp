#include "projective.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace facet::registration::detail {

CameraFit FitTargetCamera(const PointCloud& cloud) {
  if (cloud.intrinsics) {
    // Given intrinsics are checked on a grid (kGivenCheckColumns × kGivenCheckRows): measuring them
    // at every pixel was 44 M instructions of a 307 k-pixel Kinect call (5.8 %).
    const CameraFit given = FitCameraModel(cloud, {.radial = true,
                                                   .max_rms_px = kMaxPinholeRmsPx,
                                                   .grid_columns = kGivenCheckColumns,
                                                   .grid_rows = kGivenCheckRows});
    if (given.status == CameraFitStatus::kGiven) return given;
  }
  return FitCameraModel(cloud, {.radial = true, .max_rms_px = kMaxPinholeRmsPx});
}

ProjectiveTarget::ProjectiveTarget(const PointCloud& target, const CameraFit& fit, RayTable table,
                                   double patch_m, std::size_t neighbors)
    : cloud_(target),
      camera_(fit),
      table_(std::move(table)),
      width_(static_cast<int>(target.width)),
      height_(static_cast<int>(target.height)) {
  R_camera_frame_ = fit.T_frame_camera.rotation.toRotationMatrix().transpose();
  origin_ = fit.T_frame_camera.translation;
  focal_px_ = 0.5 * (std::abs(fit.intrinsics.fx) + std::abs(fit.intrinsics.fy));
  voxel_px_m_ = patch_m * focal_px_;
  // The odd side nearest above √k: 5 for k = 20 (25 samples), 3 for k = 9.
  side_ = 2 * static_cast<int>(std::ceil((std::sqrt(static_cast<double>(neighbors)) - 1.0) / 2.0)) + 1;
  planes_.resize(target.points.size());
  done_.assign(target.points.size(), 0);
}

std::ptrdiff_t ProjectiveTarget::Nearest(const Eigen::Vector3d& pw, double limit_sq,
                                         double& distance_sq) const {
  const Eigen::Vector3d q = R_camera_frame_ * (pw - origin_);
  if (!(q.z() > 0.0)) return -1;
  double fu = 0.0, fv = 0.0;
  camera_.Project(q, fu, fv);
  if (table_.ok) {
    // The table's offsets at the model's pixel, then at the corrected one (RayTable).
    const double reach = table_.reach_px + 1.5;
    if (!(fu > -reach && fu < width_ - 1 + reach && fv > -reach && fv < height_ - 1 + reach)) return -1;
    table_.Correct(width_, height_, fu, fv);
  }
  // Beyond the image by more than the window (also NaN and huge values): no partner.
  if (!(fu > -1.5 && fu < width_ + 0.5 && fv > -1.5 && fv < height_ + 0.5)) return -1;
  const int uc = RoundToPixel(fu), vc = RoundToPixel(fv);
  std::ptrdiff_t best = -1;
  double best_sq = limit_sq;
  const Eigen::Vector3f pf = pw.cast<float>();
  if (uc >= 0 && uc < width_ && vc >= 0 && vc < height_) {
    // A noisy patch: the projected pixel itself (Nearest's comment); the window where it misses.
    const std::size_t i = static_cast<std::size_t>(vc) * width_ + uc;
    if (Plane(i).noisy) {
      const double d2 = static_cast<double>((cloud_.points[i] - pf).squaredNorm());
      if (d2 <= best_sq) {
        distance_sq = d2;
        return static_cast<std::ptrdiff_t>(i);
      }
    }
  }
  for (int v = std::max(vc - 1, 0); v <= std::min(vc + 1, height_ - 1); ++v)
    for (int u = std::max(uc - 1, 0); u <= std::min(uc + 1, width_ - 1); ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * width_ + u;
      const double d2 = static_cast<double>((cloud_.points[i] - pf).squaredNorm());
      if (d2 <= best_sq) {  // false for a NaN pixel
        best_sq = d2;
        best = static_cast<std::ptrdiff_t>(i);
      }
    }
  distance_sq = best_sq;
  return best;
}

void ProjectiveTarget::ComputePlane(std::size_t index) const {
  PixelPlane& out = planes_[index];
  done_[index] = 1;
  const Eigen::Vector3f& p = cloud_.points[index];
  if (!p.allFinite()) return;
  const double z = (R_camera_frame_ * (p.cast<double>() - origin_)).z();
  // side × side pixels `step` apart, step = one voxel at this depth (at least a pixel): about
  // normal_neighbors samples a voxel apart, as the kd-tree's k nearest of the reduced cloud, at a
  // fixed cost however dense the image (every pixel of the Kinect's 33×33 windows: 724 ms a call).
  constexpr int kMaxStep = 64;  // [px]: a bound for pixels very near the camera
  // The ratio clamped before rounding (RoundToPixel, inline: std::lround is a library call); the same
  // step as rounding first and clamping after.
  const int step = RoundToPixel(std::clamp(voxel_px_m_ / z, 1.0, static_cast<double>(kMaxStep)));
  const int half = (side_ - 1) / 2;
  const int u = static_cast<int>(index % static_cast<std::size_t>(width_));
  const int v = static_cast<int>(index / static_cast<std::size_t>(width_));
  // The samples within the window's metric half-diagonal of the centre, in 3D: as a k-NN
  // neighbourhood, a window over a depth edge keeps its own surface only (a window's moments mixed
  // the box's face with the wall behind it, whose tilted normals pushed the SR-3000 pair 28 cm
  // sideways, reported converged).
  // On a surface seen obliquely, samples `step` pixels apart lie farther apart in 3D than the
  // fronto-parallel z·step / f: measured per axis, to the nearer of the two samples beside the
  // centre (the far one may be across a depth edge), at least the fronto-parallel spacing and at
  // most kMaxStretch times it.
  const double pixel_m = z / focal_px_;
  const double fronto = step * pixel_m;
  auto spacing = [&](int du, int dv) {
    double best = std::numeric_limits<double>::infinity();
    for (int sign : {-1, 1}) {
      const int uu = u + sign * du, vv = v + sign * dv;
      if (uu < 0 || uu >= width_ || vv < 0 || vv >= height_) continue;
      const double d = static_cast<double>((cloud_.points[static_cast<std::size_t>(vv) * width_ + uu] - p).norm());
      if (d < best) best = d;  // false for NaN
    }
    return std::isfinite(best) ? std::clamp(best, fronto, kMaxStretch * fronto) : fronto;
  };
  const double su = spacing(step, 0), sv = spacing(0, step);
  // The corner sample's distance on that plane, with half a pixel for the rounding of each axis.
  const double ru = half * su + 0.5 * pixel_m, rv = half * sv + 0.5 * pixel_m;
  const float radius = static_cast<float>(std::sqrt(ru * ru + rv * rv));
  const float radius_sq = radius * radius;
  // Moments about the centre pixel, fitted as every plane of the library (PlaneAccumulator::Fit:
  // the closed-form 3×3 solve, its collinearity test). The sums are those PlaneAccumulator::Add
  // forms, in the same order (so the same bits), with the 6 distinct products of the symmetric
  // Σ d dᵀ instead of 9, and the columns clipped to the image once per patch instead of per sample.
  // The products and sums run two lanes at a time (Eigen's packets): each lane is the scalar
  // product and sum it was, in the same order, so the sums keep their bits.
  const int i_lo = std::max(-half, -(u / step)), i_hi = std::min(half, (width_ - 1 - u) / step);
  std::uint64_t n = 0;
  double sz = 0.0, sxy = 0.0, szz = 0.0;
  Eigen::Array2d s_x_y = Eigen::Array2d::Zero();    // (Σ dx, Σ dy)
  Eigen::Array2d s_xx_yy = Eigen::Array2d::Zero();  // (Σ dx dx, Σ dy dy)
  Eigen::Array2d s_xz_yz = Eigen::Array2d::Zero();  // (Σ dx dz, Σ dy dz)
  for (int j = -half; j <= half; ++j) {
    const int vv = v + j * step;
    if (vv < 0 || vv >= height_) continue;
    const Eigen::Vector3f* row = cloud_.points.data() + static_cast<std::size_t>(vv) * width_ + u;
    for (int i = i_lo; i <= i_hi; ++i) {
      const Eigen::Vector3f d = row[i * step] - p;
      if (!(d.squaredNorm() <= radius_sq)) continue;  // also NaN
      const Eigen::Array2d xy = d.head<2>().cast<double>().array();
      const double dz = d.z();
      ++n;
      s_x_y += xy;
      sz += dz;
      s_xx_yy += xy * xy;
      s_xz_yz += xy * dz;
      sxy += xy(0) * xy(1);
      szz += dz * dz;
    }
  }
  Eigen::Matrix3d sum_sq;
  sum_sq << s_xx_yy(0), sxy, s_xz_yz(0), sxy, s_xx_yy(1), s_xz_yz(1), s_xz_yz(0), s_xz_yz(1), szz;
  const PlaneAccumulator m =
      PlaneAccumulator::FromSums(Eigen::Vector3d::Zero(), n, Eigen::Vector3d(s_x_y(0), s_x_y(1), sz), sum_sq);
  if (m.count() < 6) return;
  const PlaneFit fit = m.Fit();
  if (!fit.valid || !fit.eigenvectors.col(0).allFinite()) return;  // collinear
  out.normal = fit.eigenvectors.col(0).cast<float>().normalized();
  // √λ1 against half the footprint z / f of one pixel (PixelPlane::noisy).
  out.noisy = fit.eigenvalues(0) > 0.25 * pixel_m * pixel_m;
}

}  // namespace facet::registration::detail
