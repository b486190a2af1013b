#pragma once
/// \file The 2D frame of a plane, seed 000 §III-A: translate by t = d·n so that the plane passes
/// through the origin, rotate about z by −α so that the normal lies in the z–x plane, then about y
/// by −β so that it becomes (0, 0, 1); the first two coordinates are the plane coordinates (u, v).
///   sin α = n_y / √(n_x² + n_y²), cos α = n_x / √(n_x² + n_y²)   (α = 0 when n ∥ z)
///   sin β = √(n_x² + n_y²),       cos β = n_z
/// The basis is deterministic (a function of the normal only) and right-handed: u × v = n, so a
/// ring counter-clockwise in (u, v) is counter-clockwise seen from the normal.
#include <Eigen/Core>

#include "facet/core/plane.hpp"

namespace facet::polygon {

struct PlaneFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();   ///< [m] foot of the perpendicular from 0: −d·n
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX();  ///< unit, in-plane
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY();  ///< unit, in-plane, u × v = normal
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit plane normal

  /// The seed 000 frame of `plane` (its normal must be unit length).
  static PlaneFrame Of(const Plane& plane);
  /// Plane coordinates of p (the out-of-plane part, the noise, is dropped) [m].
  Eigen::Vector2d ToPlane(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = p - origin;
    return {axis_u.dot(q), axis_v.dot(q)};
  }
  /// The point of the plane with plane coordinates uv [m].
  Eigen::Vector3d ToWorld(const Eigen::Vector2d& uv) const { return origin + uv.x() * axis_u + uv.y() * axis_v; }
};

}  // namespace facet::polygon
