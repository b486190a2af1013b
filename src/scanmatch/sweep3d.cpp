#include "facet/scanmatch/sweep3d.hpp"

#include "facet/polygon/raw_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"

namespace facet::scanmatch {

Pose3 DefaultUpwardLaserMount() {
  Eigen::Matrix3d R;  // columns: the laser's x (up), y (left), z (= x × y, backwards) in the robot frame
  R << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  return Pose3(Eigen::Quaterniond(R), Eigen::Vector3d(0.0, 0.0, 0.3));
}

void Validate(const SweepConfig& c) {
  const char* n = "SweepConfig";
  RequireConfig(n, c.T_robot_laser.translation.allFinite() && c.T_robot_laser.rotation.coeffs().allFinite(),
                "T_robot_laser", 0.0, "finite");
  RequireConfig(n, c.min_range_m >= 0.0, "min_range_m", c.min_range_m, ">= 0");
  RequireConfig(n, c.max_range_m > c.min_range_m, "max_range_m", c.max_range_m, "> min_range_m");
  RequireConfig(n, c.max_time_gap_s > 0.0, "max_time_gap_s", c.max_time_gap_s, "> 0");
  RequireConfig(n, c.max_edge_m >= 0.0, "max_edge_m", c.max_edge_m, ">= 0");
  RequireConfig(n, c.max_edge_relative >= 0.0, "max_edge_relative", c.max_edge_relative, ">= 0");
}

namespace {

/// The pose at time t, or false when t is not within max_gap of the neighbouring poses.
bool PoseAt(const std::vector<double>& times, const std::vector<Pose2>& poses, double t, double max_gap,
            Pose2& out) {
  if (times.empty() || !std::isfinite(t)) return false;
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  const std::size_t hi = std::size_t(it - times.begin());
  if (hi == 0 || hi == times.size()) {
    const std::size_t k = hi == 0 ? 0 : times.size() - 1;
    if (std::abs(times[k] - t) > max_gap) return false;
    out = poses[k];
    return true;
  }
  const std::size_t lo = hi - 1;
  const double span = times[hi] - times[lo];
  if (t - times[lo] > max_gap && times[hi] - t > max_gap) return false;
  const double w = span > 0.0 ? (t - times[lo]) / span : 0.0;
  const Pose2& a = poses[lo];
  const Pose2& b = poses[hi];
  out = Pose2(a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), WrapAngle(a.theta + w * WrapAngle(b.theta - a.theta)));
  return true;
}

}  // namespace

SweepCloud PlaceSweep(const std::vector<LaserScan2D>& upward, const std::vector<double>& pose_times_s,
                      const std::vector<Pose2>& poses, const SweepConfig& config) {
  Validate(config);
  if (pose_times_s.size() != poses.size())
    throw std::invalid_argument("PlaceSweep: " + std::to_string(pose_times_s.size()) + " time stamps for " +
                                std::to_string(poses.size()) + " poses");
  SweepCloud sweep;
  std::vector<const LaserScan2D*> rows;
  std::vector<Pose2> row_poses;
  std::size_t beams = 0;
  for (const LaserScan2D& s : upward) {
    Pose2 pose;
    if (!PoseAt(pose_times_s, poses, s.timestamp_s, config.max_time_gap_s, pose)) {
      ++sweep.dropped_time;
      continue;
    }
    if (rows.empty()) beams = s.size();
    if (s.size() != beams || beams == 0) {
      ++sweep.dropped_shape;
      continue;
    }
    rows.push_back(&s);
    row_poses.push_back(pose);
  }
  if (rows.empty()) {
    sweep.cloud.frame_id = "world";
    return sweep;
  }
  sweep.cloud = PointCloud::Organized(std::uint32_t(beams), std::uint32_t(rows.size()));
  sweep.cloud.frame_id = "world";
  sweep.range_m.assign(sweep.cloud.size(), 0.0f);
  for (std::size_t v = 0; v < rows.size(); ++v) {
    const LaserScan2D& s = *rows[v];
    sweep.times_s.push_back(s.timestamp_s);
    const Pose3 T_world_laser = Pose3::FromPose2(row_poses[v]) * config.T_robot_laser;
    for (std::size_t u = 0; u < beams; ++u) {
      const double r = s.ranges_m[u];
      if (!s.IsReturn(u) || !std::isfinite(r) || r < config.min_range_m || r > config.max_range_m) {
        ++sweep.dropped_readings;
        continue;
      }
      const double a = s.BeamAngle(u);
      const std::size_t i = sweep.cloud.Index(std::uint32_t(u), std::uint32_t(v));
      sweep.cloud.points[i] = (T_world_laser * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0)).cast<float>();
      sweep.range_m[i] = float(r);
    }
  }
  return sweep;
}

TriangleMesh MeshSweep(const SweepCloud& sweep, const SweepConfig& config) {
  Validate(config);
  polygon::RawMeshConfig mesh;
  mesh.max_edge_m = config.max_edge_m;
  mesh.max_edge_relative = config.max_edge_relative;
  return polygon::MeshOrganized(sweep.cloud, sweep.range_m, mesh);
}

}  // namespace facet::scanmatch
