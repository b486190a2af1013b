#pragma once
// Simulated frames with ground-truth labels and planes for the polygon tests.
#include <map>

#include "facet/core/plane_accumulator.hpp"
#include "facet/sensor/ray_caster.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::polygon::testing {

struct GroundTruthFrame {
  PointCloud cloud;
  std::vector<std::uint32_t> labels;  // the simulator's plane_id
  std::vector<Plane> planes;          // planes[k − 1]: fitted to the points of plane_id k
  Pose3 T_world_sensor;
};

inline GroundTruthFrame Simulate(const sensor::Scene& scene, const Pose3& T_world_body,
                                 const sensor::RangeCameraConfig& camera, std::uint64_t seed = 1) {
  GroundTruthFrame f;
  const sensor::RayCaster caster(scene);
  f.T_world_sensor = sensor::CameraPose(T_world_body);
  f.cloud = sensor::SimulateRangeCamera(caster, camera, f.T_world_sensor, seed);
  const ExtraField* gt = f.cloud.FindExtra("plane_id");
  f.labels.assign(f.cloud.size(), 0);
  std::uint32_t max_id = 0;
  for (std::size_t i = 0; i < f.cloud.size(); ++i) {
    f.labels[i] = f.cloud.IsValid(i) ? static_cast<std::uint32_t>(gt->values[i]) : 0;
    max_id = std::max(max_id, f.labels[i]);
  }
  std::vector<PlaneAccumulator> acc(max_id + 1);
  for (std::size_t i = 0; i < f.cloud.size(); ++i)
    if (f.labels[i] != 0) acc[f.labels[i]].Add(f.cloud.points[i].cast<double>());
  for (std::uint32_t k = 1; k <= max_id; ++k) {
    const PlaneFit fit = acc[k].Fit();
    f.planes.push_back(fit.valid ? fit.plane.FacingViewpoint(Eigen::Vector3d::Zero()) : Plane{});
  }
  return f;
}

/// Σ over the pixels labelled k of the area of the pixel's footprint on plane k: the four corner
/// rays (u ± ½, v ± ½) cut with the plane.
inline std::map<std::uint32_t, double> PixelFootprintAreas(const GroundTruthFrame& f) {
  std::map<std::uint32_t, double> area;
  const CameraIntrinsics& k = *f.cloud.intrinsics;
  for (std::uint32_t v = 0; v < f.cloud.height; ++v)
    for (std::uint32_t u = 0; u < f.cloud.width; ++u) {
      const std::uint32_t l = f.labels[f.cloud.Index(u, v)];
      if (l == 0) continue;
      const Plane& p = f.planes[l - 1];
      Eigen::Vector3d c[4];
      const double du[4] = {-0.5, 0.5, 0.5, -0.5}, dv[4] = {-0.5, -0.5, 0.5, 0.5};
      for (int j = 0; j < 4; ++j) {
        const Eigen::Vector3d r = k.RayThroughPixel(u + du[j], v + dv[j]);
        c[j] = r * (-p.d / p.normal.dot(r));
      }
      area[l] += 0.5 * ((c[1] - c[0]).cross(c[2] - c[0]).norm() + (c[2] - c[0]).cross(c[3] - c[0]).norm());
    }
  return area;
}

}  // namespace facet::polygon::testing
