#pragma once
/// \file Synthetic scene geometry for the sensor simulator: planar polygons with holes, posed
/// boxes, finite cylinders and spheres, each carrying ground-truth labels. World frame: z up,
/// metres.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "facet/core/pose.hpp"

namespace facet::sensor {

/// Ground-truth class of a primitive (per point: extra field "class").
enum class SurfaceClass : std::uint32_t { kNone = 0, kSurface = 1, kLinear = 2, kVegetation = 3 };

/// Ground truth carried by every primitive and copied to each point that hits it.
struct Labels {
  std::uint32_t plane_id = 0;   ///< id of the plane the face lies on; 0 for non-planar faces
  std::uint32_t object_id = 0;  ///< id of the object (a wall, a box, a plant); 0 = background
  SurfaceClass surface_class = SurfaceClass::kNone;  ///< 1 surface, 2 linear, 3 vegetation
};

/// A planar polygon with holes. The plane is spanned by the orthonormal axes (axis_u, axis_v)
/// through `origin`; rings are given in those plane coordinates [m]. A point of the plane is
/// inside when it is inside the outer ring and inside no hole (even-odd rule over all rings,
/// so rings must not cross). Either side is hit.
struct Polygon {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();   ///< [m] plane coordinate (0, 0)
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX();  ///< unit, in-plane
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY();  ///< unit, in-plane, ⟂ axis_u
  std::vector<Eigen::Vector2d> outer;                 ///< [m] >= 3 vertices, either winding
  std::vector<std::vector<Eigen::Vector2d>> holes;    ///< [m] each >= 3 vertices
  Labels labels;

  Eigen::Vector3d Normal() const { return axis_u.cross(axis_v); }
  Eigen::Vector3d ToWorld(const Eigen::Vector2d& uv) const {
    return origin + uv.x() * axis_u + uv.y() * axis_v;
  }
};

/// A box of half extents `half_extents` centred on the origin of frame `box`, placed by
/// T_world_box. Face k (0: −x, 1: +x, 2: −y, 3: +y, 4: −z, 5: +z of the box frame) gets
/// plane_id = labels.plane_id + k when labels.plane_id != 0, else 0.
struct Box {
  Pose3 T_world_box;
  Eigen::Vector3d half_extents = Eigen::Vector3d::Constant(0.5);  ///< [m], each > 0
  Labels labels;
};

/// A finite cylinder from `base` to `top` (the axis), closed by two discs when `capped`.
/// Non-planar: use plane_id 0.
struct Cylinder {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d top = Eigen::Vector3d::UnitZ();  ///< [m], != base
  double radius_m = 0.05;                          ///< [m], > 0
  bool capped = true;
  Labels labels;
};

/// A sphere (leaves and other small clutter). Non-planar: use plane_id 0.
struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< [m]
  double radius_m = 0.05;                            ///< [m], > 0
  Labels labels;
};

/// Everything a sensor can see.
struct Scene {
  std::vector<Polygon> polygons;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Sphere> spheres;

  std::size_t size() const { return polygons.size() + boxes.size() + cylinders.size() + spheres.size(); }
};

/// Polygon through the 3D vertices of a planar outer ring (the plane is fitted by Newell's
/// method; axis_u points from vertex 0 to vertex 1). Holes, if any, are 3D rings on that plane.
/// Throws std::invalid_argument when the ring has fewer than 3 vertices or is degenerate.
Polygon MakePolygon(const std::vector<Eigen::Vector3d>& outer, const Labels& labels,
                    const std::vector<std::vector<Eigen::Vector3d>>& holes = {});

/// Rectangle with one corner at `corner` and edges `edge_u`, `edge_v` (perpendicular).
Polygon MakeRectangle(const Eigen::Vector3d& corner, const Eigen::Vector3d& edge_u,
                      const Eigen::Vector3d& edge_v, const Labels& labels);

/// Axis-aligned box between `min` and `max` (world frame).
Box MakeAlignedBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max, const Labels& labels);

/// Throws std::invalid_argument naming the primitive (kind and index) and the field when a
/// primitive is malformed (non-finite numbers, axes not orthonormal, radius <= 0, rings too short).
void Validate(const Scene& scene);

}  // namespace facet::sensor
