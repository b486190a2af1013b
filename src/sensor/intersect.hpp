#pragma once
// Ray–primitive intersection tests of the ray caster (internal). Each test takes a ray
// origin o and unit direction d, accepts a hit at t in (t_min, t_best), and on success lowers
// t_best and fills hit.hit, hit.normal (not yet oriented) and hit.labels.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "facet/sensor/ray_caster.hpp"

namespace facet::sensor::detail {

/// `normal` is the polygon's unit normal, `bounds_uv` the 2D bounds of its outer ring.
bool IntersectPolygon(const Polygon& polygon, const Eigen::Vector3d& normal,
                      const Eigen::AlignedBox2d& bounds_uv, const Eigen::Vector3d& o,
                      const Eigen::Vector3d& d, double t_min, double& t_best, Hit& hit);
bool IntersectBox(const Box& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                  double& t_best, Hit& hit);
bool IntersectCylinder(const Cylinder& cylinder, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                       double t_min, double& t_best, Hit& hit);
bool IntersectSphere(const Sphere& sphere, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                     double& t_best, Hit& hit);

/// Even-odd point-in-ring test (points on an edge may fall either way).
bool InsideRing(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& p);

}  // namespace facet::sensor::detail
