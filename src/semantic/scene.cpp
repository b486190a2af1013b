#include "facet/semantic/scene.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace facet::semantic {

ObservedScene ObserveScene(const PointCloud& cloud, const SegmentationResult& seg, const RelationConfig& config) {
  if (seg.labels.size() != cloud.size())
    throw std::invalid_argument("ObserveScene: " + std::to_string(seg.labels.size()) + " labels for " +
                                std::to_string(cloud.size()) + " points");
  ObservedScene s;
  s.points.resize(seg.planes.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::uint32_t l = seg.labels[i];
    if (l == 0 || l > seg.planes.size() || !cloud.IsValid(i)) continue;
    s.points[l - 1].push_back(cloud.points[i].cast<double>());
  }
  for (std::size_t k = 0; k < seg.planes.size(); ++k) {
    PlaneObservation o;
    o.plane = seg.planes[k].plane;
    o.centroid = seg.planes[k].centroid;
    o.points = seg.planes[k].point_count;
    o.extent = MeasureExtent(o.plane, s.points[k], config);
    s.planes.push_back(o);
  }
  return s;
}

Eigen::Vector3d LevelledUp(const std::vector<PlaneObservation>& planes, const RelationConfig& config) {
  Validate(config);
  const double cos_tol = std::cos(config.orientation_tol_deg * std::numbers::pi / 180.0);
  const PlaneObservation* best = nullptr;
  for (const PlaneObservation& p : planes)
    if (p.plane.normal.allFinite() && std::abs(p.plane.normal.dot(config.up)) >= cos_tol &&
        (best == nullptr || p.points > best->points))
      best = &p;
  if (best == nullptr) return config.up;
  const Eigen::Vector3d n = best->plane.normal.normalized();
  return n.dot(config.up) < 0 ? Eigen::Vector3d(-n) : n;
}

void RemeasureExtents(ObservedScene& scene, const RelationConfig& config) {
  for (std::size_t k = 0; k < scene.planes.size() && k < scene.points.size(); ++k)
    if (!scene.points[k].empty()) scene.planes[k].extent = MeasureExtent(scene.planes[k].plane, scene.points[k], config);
}

std::vector<ModelPlane> ModelPlanes(const ObservedScene& scene, const std::vector<std::size_t>& labels) {
  if (labels.size() != scene.planes.size())
    throw std::invalid_argument("ModelPlanes: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(scene.planes.size()) + " planes");
  std::vector<ModelPlane> out;
  for (std::size_t k = 0; k < labels.size(); ++k) {
    ModelPlane p = DescribeModelPlane(scene.points[k], labels[k], scene.planes[k].plane);
    if (p.points < 3) {  // keep the segmentation's plane when its points are not at hand
      p.plane = scene.planes[k].plane;
      p.centroid = scene.planes[k].centroid;
    }
    p.members = {k};
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace facet::semantic
