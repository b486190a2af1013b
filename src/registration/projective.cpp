#include "projective.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace facet::registration::detail {

PinholeFit FitPinhole(const PointCloud& cloud) {
  PinholeFit fit;
  if (!cloud.organized() || cloud.width == 0 ||
      static_cast<std::size_t>(cloud.width) * cloud.height != cloud.points.size()) {
    fit.reason = "the target is not organized (height " + std::to_string(cloud.height) + ")";
    return fit;
  }
  const Pose3 S = cloud.sensor_pose.Inverse();
  const Eigen::Matrix3d R = S.rotation.toRotationMatrix();
  // Normal equations of u = fx·a + cx (a = x/z) and v = fy·b + cy (b = y/z).
  double n = 0, sa = 0, saa = 0, su = 0, sau = 0, sb = 0, sbb = 0, sv = 0, sbv = 0;
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3f& p = cloud.At(u, v);
      if (!p.allFinite()) continue;
      const Eigen::Vector3d q = R * p.cast<double>() + S.translation;
      if (!(q.z() > 0.0)) {
        fit.reason = "a target pixel lies at z <= 0 in the sensor frame: not a pinhole image";
        return fit;
      }
      const double a = q.x() / q.z(), b = q.y() / q.z();
      n += 1;
      sa += a, saa += a * a, su += u, sau += a * u;
      sb += b, sbb += b * b, sv += v, sbv += b * v;
    }
  if (n < 6) {
    fit.reason = "the target has fewer than 6 valid pixels";
    return fit;
  }
  const double da = n * saa - sa * sa, db = n * sbb - sb * sb;
  if (!(da > 0.0) || !(db > 0.0)) {
    fit.reason = "the target's pixels span no image area";
    return fit;
  }
  Pinhole& k = fit.pinhole;
  k.fx = (n * sau - sa * su) / da;
  k.cx = (su - k.fx * sa) / n;
  k.fy = (n * sbv - sb * sv) / db;
  k.cy = (sv - k.fy * sb) / n;
  double sq = 0.0;
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3f& p = cloud.At(u, v);
      if (!p.allFinite()) continue;
      const Eigen::Vector3d q = R * p.cast<double>() + S.translation;
      const double du = k.fx * q.x() / q.z() + k.cx - u, dv = k.fy * q.y() / q.z() + k.cy - v;
      sq += du * du + dv * dv;
    }
  k.rms_px = std::sqrt(sq / n);
  if (!(k.rms_px <= kMaxPinholeRmsPx) || !(std::abs(k.fx) > 0.0) || !(std::abs(k.fy) > 0.0)) {
    fit.reason = "the target's pixels fit a pinhole to " + std::to_string(k.rms_px) + " px RMS, more than " +
                 std::to_string(kMaxPinholeRmsPx) + ": not a central projection";
    return fit;
  }
  fit.ok = true;
  return fit;
}

ProjectiveTarget::ProjectiveTarget(const PointCloud& target, const Pinhole& pinhole, double patch_m,
                                   std::size_t neighbors)
    : cloud_(target),
      pinhole_(pinhole),
      width_(static_cast<int>(target.width)),
      height_(static_cast<int>(target.height)) {
  const Pose3 S = target.sensor_pose.Inverse();
  R_sensor_frame_ = S.rotation.toRotationMatrix();
  t_sensor_frame_ = S.translation;
  const double f = 0.5 * (std::abs(pinhole.fx) + std::abs(pinhole.fy));
  patch_px_m_ = 0.5 * std::sqrt(static_cast<double>(neighbors)) * patch_m * f;
  planes_.resize(target.points.size());
  done_.assign(target.points.size(), 0);
}

std::ptrdiff_t ProjectiveTarget::Nearest(const Eigen::Vector3d& pw, double limit_sq, double& distance_sq) const {
  const Eigen::Vector3d q = R_sensor_frame_ * pw + t_sensor_frame_;
  if (!(q.z() > 0.0)) return -1;
  const double fu = pinhole_.fx * q.x() / q.z() + pinhole_.cx, fv = pinhole_.fy * q.y() / q.z() + pinhole_.cy;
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
  constexpr int kMaxHalfWidth = 16;  // [px]: 33×33, a bound on a near pixel's patch
  const int h = std::clamp(static_cast<int>(std::lround(patch_px_m_ / z)), 1, kMaxHalfWidth);
  // The patch's pixels within the window's metric half-diagonal of the centre, in 3D: as a k-NN
  // neighbourhood, a window over a depth edge keeps its own surface only (a window's moments mixed
  // the box's face with the wall behind it, whose tilted normals pushed the SR-3000 pair 28 cm
  // sideways, reported converged).
  const float radius = static_cast<float>(1.41421356 * (h + 0.5) * z / (0.5 * (std::abs(pinhole_.fx) + std::abs(pinhole_.fy))));
  const float radius_sq = radius * radius;
  const int u = static_cast<int>(index % static_cast<std::size_t>(width_));
  const int v = static_cast<int>(index / static_cast<std::size_t>(width_));
  PixelMoments m;
  for (int vv = std::max(v - h, 0); vv <= std::min(v + h, height_ - 1); ++vv)
    for (int uu = std::max(u - h, 0); uu <= std::min(u + h, width_ - 1); ++uu) {
      const Eigen::Vector3f& q = cloud_.points[static_cast<std::size_t>(vv) * width_ + uu];
      if (!((q - p).squaredNorm() <= radius_sq)) continue;  // also NaN
      const Eigen::Vector3d d = (q - p).cast<double>();
      m.n += 1.0;
      m.s += d;
      m.xx += d.x() * d.x(), m.xy += d.x() * d.y(), m.xz += d.x() * d.z();
      m.yy += d.y() * d.y(), m.yz += d.y() * d.z(), m.zz += d.z() * d.z();
    }
  if (m.n < 6.0) return out;
  const Eigen::Vector3d mean = m.s / m.n;
  Eigen::Matrix3d C;
  C << m.xx, m.xy, m.xz, m.xy, m.yy, m.yz, m.xz, m.yz, m.zz;
  C = C / m.n - mean * mean.transpose();
  // The closed form (Eigen's computeDirect, in double): the iterative solver was 1 900 instructions a
  // patch (callgrind, SR-3000 bench pair).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C);
  const Eigen::Vector3d ev = es.eigenvalues();
  if (!(ev(1) > 1e-12 * std::max(ev(2), 1e-300)) || !es.eigenvectors().col(0).allFinite()) return out;  // collinear
  out.centroid = p.cast<double>() + mean;
  out.normal = es.eigenvectors().col(0).cast<float>().normalized();
  return out;
}

}  // namespace facet::registration::detail
