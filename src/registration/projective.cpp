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
  for (const Eigen::Vector3f& p : target.points)
    if (p.allFinite()) {
      origin_ = p.cast<double>();
      break;
    }
  // Summed-area table: entry (u, v) holds the moments of pixels [0, u) × [0, v).
  const std::size_t W = static_cast<std::size_t>(width_) + 1;
  table_.assign(W * (static_cast<std::size_t>(height_) + 1), PixelMoments{});
  for (int v = 0; v < height_; ++v) {
    PixelMoments row;
    for (int u = 0; u < width_; ++u) {
      const Eigen::Vector3f& p = target.points[static_cast<std::size_t>(v) * width_ + u];
      if (p.allFinite()) {
        const Eigen::Vector3d d = p.cast<double>() - origin_;
        row.n += 1.0;
        row.s += d;
        row.xx += d.x() * d.x(), row.xy += d.x() * d.y(), row.xz += d.x() * d.z();
        row.yy += d.y() * d.y(), row.yz += d.y() * d.z(), row.zz += d.z() * d.z();
      }
      const PixelMoments& up = table_[static_cast<std::size_t>(v) * W + u + 1];
      PixelMoments& out = table_[static_cast<std::size_t>(v + 1) * W + u + 1];
      out.n = up.n + row.n;
      out.s = up.s + row.s;
      out.xx = up.xx + row.xx, out.xy = up.xy + row.xy, out.xz = up.xz + row.xz;
      out.yy = up.yy + row.yy, out.yz = up.yz + row.yz, out.zz = up.zz + row.zz;
    }
  }
  planes_.resize(target.points.size());
  done_.assign(target.points.size(), 0);
}

PixelMoments ProjectiveTarget::Box(int u0, int v0, int u1, int v1) const {
  const std::size_t W = static_cast<std::size_t>(width_) + 1;
  const PixelMoments& a = table_[static_cast<std::size_t>(v1 + 1) * W + u1 + 1];
  const PixelMoments& b = table_[static_cast<std::size_t>(v0) * W + u1 + 1];
  const PixelMoments& c = table_[static_cast<std::size_t>(v1 + 1) * W + u0];
  const PixelMoments& d = table_[static_cast<std::size_t>(v0) * W + u0];
  PixelMoments m;
  m.n = a.n - b.n - c.n + d.n;
  m.s = a.s - b.s - c.s + d.s;
  m.xx = a.xx - b.xx - c.xx + d.xx, m.xy = a.xy - b.xy - c.xy + d.xy, m.xz = a.xz - b.xz - c.xz + d.xz;
  m.yy = a.yy - b.yy - c.yy + d.yy, m.yz = a.yz - b.yz - c.yz + d.yz, m.zz = a.zz - b.zz - c.zz + d.zz;
  return m;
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
  constexpr int kMaxHalfWidth = 32;  // [px]: 65×65, a bound on a near pixel's patch
  const int h = std::clamp(static_cast<int>(std::lround(patch_px_m_ / z)), 1, kMaxHalfWidth);
  const int u = static_cast<int>(index % static_cast<std::size_t>(width_));
  const int v = static_cast<int>(index / static_cast<std::size_t>(width_));
  const PixelMoments m = Box(std::max(u - h, 0), std::max(v - h, 0), std::min(u + h, width_ - 1),
                             std::min(v + h, height_ - 1));
  if (m.n < 6.0) return out;
  const Eigen::Vector3d mean = m.s / m.n;
  Eigen::Matrix3d C;
  C << m.xx, m.xy, m.xz, m.xy, m.yy, m.yz, m.xz, m.yz, m.zz;
  C = C / m.n - mean * mean.transpose();
  // The iterative solver, not computeDirect: a patch's normal variance is ~1e-3 of its in-plane one.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  const Eigen::Vector3d ev = es.eigenvalues();
  if (!(ev(1) > 1e-12 * std::max(ev(2), 1e-300)) || !es.eigenvectors().col(0).allFinite()) return out;  // collinear
  out.centroid = origin_ + mean;
  out.normal = es.eigenvectors().col(0).cast<float>().normalized();
  return out;
}

}  // namespace facet::registration::detail
