#pragma once
// Simulated 3D laser scans (seed 003's pitching scanner, 360°) of the simulator's indoor scenes,
// segmented by region growing, with the ground-truth plane of every segmented plane.
#include <map>

#include "facet/segmentation/region_growing.hpp"
#include "facet/semantic/scene.hpp"
#include "facet/sensor/ray_caster.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::semantic::testing {

struct ScannedScene {
  ObservedScene scene;                 ///< planes of every scan, in the world frame used
  std::vector<std::uint32_t> truth;    ///< simulator plane_id of each plane (majority of its points)
};

inline sensor::Laser3DConfig Scanner360() {
  sensor::Laser3DConfig c;
  c.scan.beams = 361;
  c.scan.fov_deg = 360.0;
  c.tilt_steps = 91;
  c.tilt_min_deg = -60.0;
  c.tilt_max_deg = 60.0;
  return c;
}

/// Scans from `T_true` (the simulator pose) and puts the points into the world with `T_used`
/// (a registration that may be slightly wrong), then segments and appends to `out`.
inline void AddScan(const sensor::RayCaster& caster, const Pose3& T_true, const Pose3& T_used, std::uint64_t seed,
                    const RelationConfig& relations, ScannedScene& out) {
  PointCloud cloud = sensor::SimulateLaser3D(caster, Scanner360(), T_true, seed);
  for (auto& p : cloud.points)
    if (std::isfinite(p.x())) p = (T_used * p.cast<double>()).cast<float>();
  const SegmentationResult seg = GrowRegionsOrganized(cloud, {});
  const ObservedScene s = ObserveScene(cloud, seg, relations);
  const ExtraField* gt = cloud.FindExtra("plane_id");
  std::vector<std::map<std::uint32_t, std::size_t>> votes(seg.planes.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (seg.labels[i] != 0) ++votes[seg.labels[i] - 1][static_cast<std::uint32_t>(gt->values[i])];
  for (std::size_t k = 0; k < seg.planes.size(); ++k) {
    std::uint32_t best = 0;
    std::size_t count = 0;
    for (const auto& [id, n] : votes[k])
      if (n > count) {
        best = id;
        count = n;
      }
    out.truth.push_back(best);
    out.scene.planes.push_back(s.planes[k]);
    out.scene.points.push_back(s.points[k]);
  }
}

/// A small rotation [deg] about `axis` and a shift [m]: a slightly wrong registration.
inline Pose3 Perturbed(const Pose3& p, double deg, const Eigen::Vector3d& axis, const Eigen::Vector3d& shift) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(deg * 3.14159265358979 / 180.0, axis.normalized()));
  return Pose3(q * p.rotation, p.translation + shift);
}

/// The simulator's room scanned twice (360° laser), the second scan registered slightly wrong
/// (0.7° about a skew axis, 2–3 cm shift). `scene` is the room (default: sensor::MakeRoom({})).
inline ScannedScene TwoRoomScans(const sensor::Scene& room = sensor::MakeRoom({})) {
  const sensor::RayCaster caster(room);
  ScannedScene s;
  const Pose3 a(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.5, 2.0, 1.2));
  const Pose3 b(Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(4.0, 1.6, 1.2));
  AddScan(caster, a, a, 11, {}, s);
  AddScan(caster, b, Perturbed(b, 0.7, Eigen::Vector3d(0.3, 1, 0.8), Eigen::Vector3d(0.02, -0.03, 0.01)), 12, {}, s);
  return s;
}

}  // namespace facet::semantic::testing
