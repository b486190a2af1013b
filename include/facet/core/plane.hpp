#pragma once
/// \file An infinite plane in Hessian normal form: n·p + d = 0 with |n| = 1, so that the signed
/// distance of p is n·p + d [m].
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace facet {

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit normal
  double d = 0.0;                                      ///< [m], offset: n·p + d = 0

  /// Plane through `point` with normal `normal` (normalised here; must be non-zero).
  static Plane FromPointNormal(const Eigen::Vector3d& point, const Eigen::Vector3d& normal);
  /// Plane through three points; nullopt when they are (nearly) collinear.
  static std::optional<Plane> FromPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const Eigen::Vector3d& c);

  double SignedDistance(const Eigen::Vector3d& p) const { return normal.dot(p) + d; }
  Eigen::Vector3d Project(const Eigen::Vector3d& p) const { return p - SignedDistance(p) * normal; }
  /// The same plane with the normal turned so that `viewpoint` lies on its positive side.
  Plane FacingViewpoint(const Eigen::Vector3d& viewpoint) const;
  /// Angle between the normals [rad] in [0, pi].
  double AngleTo(const Plane& other) const;
};

}  // namespace facet
