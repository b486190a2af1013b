#include "facet/scanmatch/sweep3d.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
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
  const PointCloud& c = sweep.cloud;
  TriangleMesh mesh;
  mesh.vertices.frame_id = c.frame_id;
  std::vector<std::uint32_t> vertex(c.size(), std::numeric_limits<std::uint32_t>::max());
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.IsValid(i)) {
      vertex[i] = std::uint32_t(mesh.vertices.points.size());
      mesh.vertices.points.push_back(c.points[i]);
    }
  mesh.vertices.width = std::uint32_t(mesh.vertices.points.size());
  if (!c.organized() || sweep.range_m.size() != c.size()) return mesh;
  const auto close = [&](std::size_t a, std::size_t b) {
    const double limit = config.max_edge_m + config.max_edge_relative * std::min(sweep.range_m[a], sweep.range_m[b]);
    return (c.points[a] - c.points[b]).norm() <= limit;
  };
  const auto valid = [&](std::size_t i) { return vertex[i] != std::numeric_limits<std::uint32_t>::max(); };
  const auto add = [&](std::size_t a, std::size_t b, std::size_t d) {
    if (valid(a) && valid(b) && valid(d) && close(a, b) && close(b, d) && close(d, a))
      mesh.triangles.push_back({vertex[a], vertex[b], vertex[d]});
  };
  for (std::uint32_t v = 0; v + 1 < c.height; ++v)
    for (std::uint32_t u = 0; u + 1 < c.width; ++u) {
      const std::size_t p00 = c.Index(u, v), p10 = c.Index(u + 1, v), p01 = c.Index(u, v + 1),
                        p11 = c.Index(u + 1, v + 1);
      const int present = int(valid(p00)) + int(valid(p10)) + int(valid(p01)) + int(valid(p11));
      if (present < 3) continue;
      if (present == 3) {  // the one triangle of the three present corners
        std::array<std::size_t, 3> t{};
        std::size_t k = 0;
        for (const std::size_t p : {p00, p10, p11, p01})
          if (valid(p)) t[k++] = p;
        add(t[0], t[1], t[2]);
        continue;
      }
      // Split along the shorter diagonal.
      if ((c.points[p00] - c.points[p11]).squaredNorm() <= (c.points[p10] - c.points[p01]).squaredNorm()) {
        add(p00, p10, p11);
        add(p00, p11, p01);
      } else {
        add(p00, p10, p01);
        add(p10, p11, p01);
      }
    }
  return mesh;
}

}  // namespace facet::scanmatch
