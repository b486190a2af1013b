#include "facet/scanmatch/log_scans.hpp"

#include <cmath>

namespace facet::scanmatch {

LogScans PrepareLogScans(const io::CarmenLog& log, const ScanPointsConfig& config) {
  Validate(config);
  LogScans out;
  for (const LaserScan2D& scan : log.scans) {
    if (!out.times_s.empty() && scan.timestamp_s < out.times_s.back()) {
      ++out.skipped_backwards;
      continue;
    }
    ScanPoints points = ToScanPoints(scan, config);
    out.dropped_no_return += points.dropped_no_return;
    out.dropped_invalid += points.dropped_invalid;
    out.dropped_range += points.dropped_range;
    if (points.points_robot.empty()) ++out.empty_scans;
    out.scans.push_back(std::move(points));
    out.times_s.push_back(scan.timestamp_s);
    out.odometry.push_back(scan.odometry_pose);
    out.robot_poses.push_back(scan.robot_pose);
  }
  return out;
}

}  // namespace facet::scanmatch
