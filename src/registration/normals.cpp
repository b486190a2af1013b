#include "facet/registration/normals.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "facet/core/plane_accumulator.hpp"

namespace facet::registration {

NormalEstimate EstimateNormals(const PointCloud& cloud, const search::KdTree& tree, std::size_t k) {
  if (k < 3 || k > 64) throw std::invalid_argument("EstimateNormals: k must be in 3..64, got " + std::to_string(k));
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  NormalEstimate e;
  e.normals.assign(cloud.size(), Eigen::Vector3f::Constant(kNaN));
  e.curvature.assign(cloud.size(), kNaN);
  const Eigen::Vector3d viewpoint = cloud.sensor_pose.translation;
  ForEachLocalPlaneFit(cloud, tree, k, [&](std::size_t i, const PlaneFit& fit) {
    Eigen::Vector3d n = fit.plane.normal;
    if (n.dot(viewpoint - cloud.points[i].cast<double>()) < 0.0) n = -n;
    e.normals[i] = n.cast<float>();
    e.curvature[i] = static_cast<float>(fit.curvature);
  });
  return e;
}

}  // namespace facet::registration
