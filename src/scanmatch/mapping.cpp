#include "facet/scanmatch/mapping.hpp"
#include "facet/core/validate.hpp"

#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

namespace facet::scanmatch {

void Validate(const MappingConfig& config) {
  Validate(config.field);
  Validate(config.match);
  const char* n = "MappingConfig";
  RequireConfig(n, config.pyramid_levels >= 1 && config.pyramid_levels <= 8, "pyramid_levels", config.pyramid_levels,
                "in 1..8");
  RequireConfig(n, config.local_map_scans >= 1, "local_map_scans", double(config.local_map_scans), ">= 1");
  RequireConfig(n, config.key_scan_distance_m >= 0.0, "key_scan_distance_m", config.key_scan_distance_m, ">= 0");
  RequireConfig(n, config.key_scan_angle_rad >= 0.0, "key_scan_angle_rad", config.key_scan_angle_rad, ">= 0");
  RequireConfig(n, config.min_score >= 0.0 && config.min_score <= 1.0, "min_score", config.min_score, "in [0, 1]");
}

WorldScan ToWorld(const ScanPoints& scan, const Pose2& T_world_robot) {
  WorldScan w;
  w.origin_world = T_world_robot * scan.laser_origin_robot;
  w.points_world.reserve(scan.points_robot.size());
  for (const auto& p : scan.points_robot) w.points_world.push_back(T_world_robot * p);
  return w;
}

MappingResult MapIncrementally(const std::vector<ScanPoints>& scans, const std::vector<Pose2>& odometry,
                               const Pose2& start, const MappingConfig& config) {
  Validate(config);
  if (!odometry.empty() && odometry.size() != scans.size())
    throw std::invalid_argument("MapIncrementally: " + std::to_string(odometry.size()) + " odometry poses for " +
                                std::to_string(scans.size()) + " scans");
  MappingResult result;
  result.poses.reserve(scans.size());
  std::deque<WorldScan> local;
  FieldPyramid pyramid;
  Pose2 last_key;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    // Motion prior: the odometry increment, else the last step repeated.
    Pose2 predicted = start;
    if (i > 0) {
      const Pose2& previous = result.poses.back();
      const Pose2 step = !odometry.empty() ? odometry[i - 1].Inverse() * odometry[i]
                         : i > 1          ? result.poses[i - 2].Inverse() * previous
                                          : Pose2();
      predicted = previous * step;
    }
    Pose2 pose = predicted;
    if (scans[i].points_robot.empty()) {
      ++result.empty_scans;
    } else if (!local.empty()) {
      const MatchResult m = MatchScan(pyramid, scans[i].points_robot, predicted, config.match);
      if (m.ok() && m.score >= config.min_score) {
        pose = m.T_world_robot;
        ++result.matched;
      } else {
        ++result.fallbacks;
      }
    }
    result.poses.push_back(pose);
    if (scans[i].points_robot.empty()) continue;
    const Pose2 moved = last_key.Inverse() * pose;
    if (local.empty() || std::hypot(moved.x, moved.y) >= config.key_scan_distance_m ||
        std::abs(moved.theta) >= config.key_scan_angle_rad) {
      local.push_back(ToWorld(scans[i], pose));
      if (local.size() > config.local_map_scans) local.pop_front();
      last_key = pose;
      ++result.key_scans;
      pyramid = BuildFieldPyramid({local.begin(), local.end()}, config.field, config.pyramid_levels);
    }
  }
  return result;
}

}  // namespace facet::scanmatch
