#pragma once
/// \file Nearest-hit ray casting against a Scene through a bounding-volume hierarchy (median
/// split on the longest axis of the primitive centroids, leaves of <= 4 primitives).
///
/// Thread safety: a RayCaster is immutable after construction; Cast may be called from several
/// threads at once.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "facet/sensor/scene.hpp"

namespace facet::sensor {

/// The nearest intersection of a ray, or hit == false.
struct Hit {
  bool hit = false;
  double range_m = 0.0;                              ///< [m] distance along the unit ray
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< [m] world frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit surface normal, facing the ray origin
  Labels labels;                                     ///< of the face hit (box faces: per face)
};

class RayCaster {
 public:
  /// Validates the scene (see Validate(Scene)) and builds the hierarchy; the scene is copied.
  explicit RayCaster(Scene scene);

  /// Nearest hit with range in (min_range_m, max_range_m] along origin + t·direction;
  /// `direction` need not be unit length (it is normalised). A zero direction never hits.
  Hit Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double min_range_m = 1e-9,
           double max_range_m = 1e30) const;

  const Scene& scene() const { return scene_; }
  std::size_t NodeCount() const { return nodes_.size(); }

 private:
  enum class Kind : std::uint8_t { kPolygon, kBox, kCylinder, kSphere };
  struct Ref {
    Kind kind;
    std::uint32_t index;
  };
  struct Node {
    Eigen::AlignedBox3d bounds;
    std::uint32_t first = 0;  ///< leaf: first ref; inner: index of the left child
    std::uint32_t count = 0;  ///< leaf: number of refs; inner: 0 (right child = left + 1)
  };
  struct PolygonCache {  // plane and 2D bounds of each polygon
    Eigen::Vector3d normal;
    Eigen::AlignedBox2d bounds_uv;
  };

  void Build(std::uint32_t node_index, std::uint32_t begin, std::uint32_t end,
             const std::vector<Eigen::AlignedBox3d>& boxes, std::vector<std::uint32_t>& order);
  bool IntersectRef(const Ref& ref, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                    double& t_best, Hit& hit) const;

  Scene scene_;
  std::vector<PolygonCache> polygon_cache_;
  std::vector<Ref> refs_;
  std::vector<Node> nodes_;
};

}  // namespace facet::sensor
