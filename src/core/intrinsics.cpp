#include "facet/core/intrinsics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace facet {

CameraIntrinsics CameraIntrinsics::FromFieldOfView(std::uint32_t width, std::uint32_t height,
                                                   double horizontal_fov_rad, double vertical_fov_rad) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = 0.5 * width / std::tan(0.5 * horizontal_fov_rad);
  k.fy = 0.5 * height / std::tan(0.5 * vertical_fov_rad);
  k.cx = 0.5 * width - 0.5;
  k.cy = 0.5 * height - 0.5;
  return k;
}

Eigen::Vector2d CameraIntrinsics::Distort(const Eigen::Vector2d& n) const {
  const double x = n.x(), y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

Eigen::Vector2d CameraIntrinsics::Undistort(const Eigen::Vector2d& d) const {
  if (!HasDistortion()) return d;
  Eigen::Vector2d n = d;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d next = n - (Distort(n) - d);
    const double change = (next - n).squaredNorm();
    n = next;
    if (change < 1e-24) break;
  }
  return n;
}

std::optional<Eigen::Vector2d> CameraIntrinsics::Project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 0.0)) return std::nullopt;
  const Eigen::Vector2d d = Distort({p.x() / p.z(), p.y() / p.z()});
  return Eigen::Vector2d(fx * d.x() + cx, fy * d.y() + cy);
}

Eigen::Vector3d CameraIntrinsics::RayThroughPixel(double u, double v) const {
  const Eigen::Vector2d n = Undistort({(u - cx) / fx, (v - cy) / fy});
  return {n.x(), n.y(), 1.0};
}

Eigen::Vector3d CameraIntrinsics::BackProjectDepth(double u, double v, double depth_m) const {
  return RayThroughPixel(u, v) * depth_m;
}

Eigen::Vector3d CameraIntrinsics::BackProjectRange(double u, double v, double range_m) const {
  // Seed 004 eq. 6: x = s + (-x', -y', f) · D / sqrt(x'² + y'² + f²), i.e. D along the unit ray.
  return RayThroughPixel(u, v).normalized() * range_m;
}

void Validate(const CameraIntrinsics& k) {
  auto fail = [](const char* field, double value) {
    throw std::invalid_argument(std::string("CameraIntrinsics.") + field + " = " + std::to_string(value) +
                                " is out of range");
  };
  if (k.width == 0) fail("width", k.width);
  if (k.height == 0) fail("height", k.height);
  if (!(k.fx > 0.0) || !std::isfinite(k.fx)) fail("fx", k.fx);
  if (!(k.fy > 0.0) || !std::isfinite(k.fy)) fail("fy", k.fy);
  if (!std::isfinite(k.cx)) fail("cx", k.cx);
  if (!std::isfinite(k.cy)) fail("cy", k.cy);
  for (auto [name, value] : {std::pair{"k1", k.k1}, {"k2", k.k2}, {"k3", k.k3}, {"p1", k.p1}, {"p2", k.p2}})
    if (!std::isfinite(value)) fail(name, value);
}

}  // namespace facet
