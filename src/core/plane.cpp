#include "facet/core/plane.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace facet {

Plane Plane::FromPointNormal(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  const double norm = normal.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) throw std::invalid_argument("Plane::FromPointNormal: zero normal");
  Plane p;
  p.normal = normal / norm;
  p.d = -p.normal.dot(point);
  return p;
}

std::optional<Plane> Plane::FromPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const Eigen::Vector3d n = ab.cross(ac);
  const double scale = ab.norm() * ac.norm();
  if (!(scale > 0.0) || n.norm() < 1e-9 * scale) return std::nullopt;
  return FromPointNormal(a, n);
}

Plane Plane::FacingViewpoint(const Eigen::Vector3d& viewpoint) const {
  if (SignedDistance(viewpoint) >= 0.0) return *this;
  return Plane{-normal, -d};
}

double Plane::AngleTo(const Plane& other) const {
  return std::acos(std::clamp(normal.dot(other.normal), -1.0, 1.0));
}

}  // namespace facet
