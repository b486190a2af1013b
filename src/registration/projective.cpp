#include "projective.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace facet::registration::detail {

namespace {

// FitPinhole in the frame `S` maps the points into (frame → camera).
PinholeFit FitPinholeIn(const PointCloud& cloud, const Pose3& S) {
  PinholeFit fit;
  fit.T_camera_frame = S;
  if (!cloud.organized() || cloud.width == 0 ||
      static_cast<std::size_t>(cloud.width) * cloud.height != cloud.points.size()) {
    fit.reason = "the target is not organized (height " + std::to_string(cloud.height) + ")";
    return fit;
  }
  const Eigen::Matrix3d R = S.rotation.toRotationMatrix();
  // Normal equations of u = fx·a + gx·a·r² + hx·a·r⁴ + cx (a = x/z, b = y/z, r² = a² + b²) and the
  // same in v, b, fy, gy, hy, cy: linear in the coefficients.
  Eigen::Matrix4d Au = Eigen::Matrix4d::Zero(), Av = Eigen::Matrix4d::Zero();
  Eigen::Vector4d bu = Eigen::Vector4d::Zero(), bv = Eigen::Vector4d::Zero();
  double n = 0;
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3f& p = cloud.At(u, v);
      if (!p.allFinite()) continue;
      const Eigen::Vector3d q = R * p.cast<double>() + S.translation;
      if (!(q.z() > 0.0)) {
        fit.reason = "a target pixel lies at z <= 0 in the sensor frame: not a pinhole image";
        return fit;
      }
      const double a = q.x() / q.z(), b = q.y() / q.z(), r2 = a * a + b * b;
      const Eigen::Vector4d pu(a, a * r2, a * r2 * r2, 1.0), pv(b, b * r2, b * r2 * r2, 1.0);
      Au.noalias() += pu * pu.transpose();
      Av.noalias() += pv * pv.transpose();
      bu += u * pu;
      bv += v * pv;
      n += 1;
    }
  if (n < 6) {
    fit.reason = "the target has fewer than 6 valid pixels";
    return fit;
  }
  const Eigen::Vector4d xu = Au.ldlt().solve(bu), xv = Av.ldlt().solve(bv);
  if (!xu.allFinite() || !xv.allFinite()) {
    fit.reason = "the target's pixels span no image area";
    return fit;
  }
  Pinhole& k = fit.pinhole;
  k.fx = xu(0), k.gx = xu(1), k.hx = xu(2), k.cx = xu(3);
  k.fy = xv(0), k.gy = xv(1), k.hy = xv(2), k.cy = xv(3);
  double sq = 0.0;
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3f& p = cloud.At(u, v);
      if (!p.allFinite()) continue;
      const Eigen::Vector3d q = R * p.cast<double>() + S.translation;
      double pu = 0.0, pv = 0.0;
      k.Project(q, pu, pv);
      sq += (pu - u) * (pu - u) + (pv - v) * (pv - v);
    }
  k.rms_px = std::sqrt(sq / n);
  if (!(k.rms_px <= kMaxPinholeRmsPx) || !(std::abs(k.fx) > 0.0) || !(std::abs(k.fy) > 0.0)) {
    fit.reason = "the target's pixels fit a pinhole to " + std::to_string(k.rms_px) + " px RMS, more than " +
                 std::to_string(kMaxPinholeRmsPx) + ": not a central projection with radial distortion";
    return fit;
  }
  fit.ok = true;
  return fit;
}

}  // namespace

PinholeFit FitPinhole(const PointCloud& cloud) {
  const PinholeFit in_sensor = FitPinholeIn(cloud, cloud.sensor_pose.Inverse());
  if (in_sensor.ok || cloud.sensor_pose.translation.norm() + cloud.sensor_pose.rotation.vec().norm() == 0.0)
    return in_sensor;
  // A VIEWPOINT that is not the camera's (the PCL tutorial's Kinect captures carry a half turn
  // about x, which puts every pixel behind it): the cloud's own frame, when that is a pinhole image.
  PinholeFit in_frame = FitPinholeIn(cloud, Pose3());
  return in_frame.ok ? in_frame : in_sensor;
}

ProjectiveTarget::ProjectiveTarget(const PointCloud& target, const PinholeFit& fit, double patch_m,
                                   std::size_t neighbors)
    : cloud_(target),
      pinhole_(fit.pinhole),
      width_(static_cast<int>(target.width)),
      height_(static_cast<int>(target.height)) {
  const Pose3& S = fit.T_camera_frame;
  R_sensor_frame_ = S.rotation.toRotationMatrix();
  t_sensor_frame_ = S.translation;
  focal_px_ = 0.5 * (std::abs(fit.pinhole.fx) + std::abs(fit.pinhole.fy));
  voxel_px_m_ = patch_m * focal_px_;
  // The odd side nearest above √k: 5 for k = 20 (25 samples), 3 for k = 9.
  side_ = 2 * static_cast<int>(std::ceil((std::sqrt(static_cast<double>(neighbors)) - 1.0) / 2.0)) + 1;
  planes_.resize(target.points.size());
  done_.assign(target.points.size(), 0);
}

std::ptrdiff_t ProjectiveTarget::Nearest(const Eigen::Vector3d& pw, double limit_sq, double& distance_sq) const {
  const Eigen::Vector3d q = R_sensor_frame_ * pw + t_sensor_frame_;
  if (!(q.z() > 0.0)) return -1;
  double fu = 0.0, fv = 0.0;
  pinhole_.Project(q, fu, fv);
  // Beyond the image by more than the window (also NaN and huge values): no partner.
  if (!(fu > -1.5 && fu < width_ + 0.5 && fv > -1.5 && fv < height_ + 0.5)) return -1;
  const int uc = static_cast<int>(std::lround(fu)), vc = static_cast<int>(std::lround(fv));
  std::ptrdiff_t best = -1;
  double best_sq = limit_sq;
  const Eigen::Vector3f pf = pw.cast<float>();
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

const PixelPlane& ProjectiveTarget::Plane(std::size_t index) const {
  PixelPlane& out = planes_[index];
  if (done_[index] != 0) return out;
  done_[index] = 1;
  const Eigen::Vector3f& p = cloud_.points[index];
  if (!p.allFinite()) return out;
  const double z = (R_sensor_frame_ * p.cast<double>() + t_sensor_frame_).z();
  // side × side pixels `step` apart, step = one voxel at this depth (at least a pixel): about
  // normal_neighbors samples a voxel apart, as the kd-tree's k nearest of the reduced cloud, at a
  // fixed cost however dense the image (every pixel of the Kinect's 33×33 windows: 724 ms a call).
  constexpr int kMaxStep = 64;  // [px]: a bound for pixels very near the camera
  const int step = std::clamp(static_cast<int>(std::lround(voxel_px_m_ / z)), 1, kMaxStep);
  const int half = (side_ - 1) / 2;
  // The samples within the window's metric half-diagonal of the centre, in 3D: as a k-NN
  // neighbourhood, a window over a depth edge keeps its own surface only (a window's moments mixed
  // the box's face with the wall behind it, whose tilted normals pushed the SR-3000 pair 28 cm
  // sideways, reported converged).
  const float radius = static_cast<float>(1.41421356 * (half * step + 0.5) * z / focal_px_);
  const float radius_sq = radius * radius;
  const int u = static_cast<int>(index % static_cast<std::size_t>(width_));
  const int v = static_cast<int>(index / static_cast<std::size_t>(width_));
  // Moments about the centre pixel, fitted as every plane of the library (PlaneAccumulator::Fit:
  // the closed-form 3×3 solve, its collinearity test).
  PlaneAccumulator m;
  for (int j = -half; j <= half; ++j) {
    const int vv = v + j * step;
    if (vv < 0 || vv >= height_) continue;
    for (int i = -half; i <= half; ++i) {
      const int uu = u + i * step;
      if (uu < 0 || uu >= width_) continue;
      const Eigen::Vector3f& q = cloud_.points[static_cast<std::size_t>(vv) * width_ + uu];
      if (!((q - p).squaredNorm() <= radius_sq)) continue;  // also NaN
      m.Add((q - p).cast<double>());
    }
  }
  if (m.count() < 6) return out;
  const PlaneFit fit = m.Fit();
  if (!fit.valid || !fit.eigenvectors.col(0).allFinite()) return out;  // collinear
  out.normal = fit.eigenvectors.col(0).cast<float>().normalized();
  return out;
}

}  // namespace facet::registration::detail
