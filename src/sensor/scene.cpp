#include "facet/sensor/scene.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace facet::sensor {
namespace {

[[noreturn]] void Fail(const std::string& what, std::size_t index, const std::string& message) {
  throw std::invalid_argument("Scene." + what + "[" + std::to_string(index) + "]: " + message);
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

void CheckRing(const std::vector<Eigen::Vector2d>& ring, const std::string& name, std::size_t index) {
  if (ring.size() < 3)
    Fail("polygons", index, name + " has " + std::to_string(ring.size()) + " vertices (< 3)");
  for (const auto& p : ring)
    if (!p.allFinite()) Fail("polygons", index, name + " has a non-finite vertex");
}

}  // namespace

Polygon MakePolygon(const std::vector<Eigen::Vector3d>& outer, const Labels& labels,
                    const std::vector<std::vector<Eigen::Vector3d>>& holes) {
  if (outer.size() < 3)
    throw std::invalid_argument("MakePolygon: outer ring has " + std::to_string(outer.size()) +
                                " vertices (< 3)");
  // Newell's method: robust normal of a (possibly concave) planar ring.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < outer.size(); ++i) {
    const Eigen::Vector3d& a = outer[i];
    const Eigen::Vector3d& b = outer[(i + 1) % outer.size()];
    normal += Eigen::Vector3d((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                              (a.x() - b.x()) * (a.y() + b.y()));
    centroid += a;
  }
  if (!(normal.norm() > 1e-12)) throw std::invalid_argument("MakePolygon: degenerate (zero-area) outer ring");
  normal.normalize();
  Polygon poly;
  poly.labels = labels;
  poly.origin = outer.front();
  Eigen::Vector3d u = outer[1] - outer[0];
  u -= u.dot(normal) * normal;
  if (!(u.norm() > 1e-12)) throw std::invalid_argument("MakePolygon: first edge has zero length");
  poly.axis_u = u.normalized();
  poly.axis_v = normal.cross(poly.axis_u);
  auto to_uv = [&poly](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p - poly.origin;
    return Eigen::Vector2d(q.dot(poly.axis_u), q.dot(poly.axis_v));
  };
  for (const auto& p : outer) poly.outer.push_back(to_uv(p));
  for (const auto& hole : holes) {
    auto& ring = poly.holes.emplace_back();
    for (const auto& p : hole) ring.push_back(to_uv(p));
  }
  return poly;
}

Polygon MakeRectangle(const Eigen::Vector3d& corner, const Eigen::Vector3d& edge_u,
                      const Eigen::Vector3d& edge_v, const Labels& labels) {
  return MakePolygon({corner, corner + edge_u, corner + edge_u + edge_v, corner + edge_v}, labels);
}

Box MakeAlignedBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max, const Labels& labels) {
  Box box;
  box.T_world_box.translation = 0.5 * (min + max);
  box.half_extents = 0.5 * (max - min);
  box.labels = labels;
  return box;
}

void Validate(const Scene& scene) {
  for (std::size_t i = 0; i < scene.polygons.size(); ++i) {
    const Polygon& p = scene.polygons[i];
    if (!Finite(p.origin) || !Finite(p.axis_u) || !Finite(p.axis_v))
      Fail("polygons", i, "non-finite plane frame");
    if (std::abs(p.axis_u.norm() - 1.0) > 1e-6 || std::abs(p.axis_v.norm() - 1.0) > 1e-6 ||
        std::abs(p.axis_u.dot(p.axis_v)) > 1e-6)
      Fail("polygons", i, "axis_u, axis_v are not orthonormal");
    CheckRing(p.outer, "outer ring", i);
    for (const auto& hole : p.holes) CheckRing(hole, "hole ring", i);
  }
  for (std::size_t i = 0; i < scene.boxes.size(); ++i) {
    const Box& b = scene.boxes[i];
    if (!Finite(b.T_world_box.translation) || !b.T_world_box.rotation.coeffs().allFinite())
      Fail("boxes", i, "non-finite pose");
    if (!(b.half_extents.minCoeff() > 0.0) || !Finite(b.half_extents))
      Fail("boxes", i, "half_extents must be finite and > 0");
  }
  for (std::size_t i = 0; i < scene.cylinders.size(); ++i) {
    const Cylinder& c = scene.cylinders[i];
    if (!Finite(c.base) || !Finite(c.top)) Fail("cylinders", i, "non-finite axis");
    if (!((c.top - c.base).norm() > 0.0)) Fail("cylinders", i, "base == top");
    if (!(c.radius_m > 0.0) || !std::isfinite(c.radius_m))
      Fail("cylinders", i, "radius_m = " + std::to_string(c.radius_m) + " must be > 0");
  }
  for (std::size_t i = 0; i < scene.spheres.size(); ++i) {
    const Sphere& s = scene.spheres[i];
    if (!Finite(s.center)) Fail("spheres", i, "non-finite center");
    if (!(s.radius_m > 0.0) || !std::isfinite(s.radius_m))
      Fail("spheres", i, "radius_m = " + std::to_string(s.radius_m) + " must be > 0");
  }
}

}  // namespace facet::sensor
