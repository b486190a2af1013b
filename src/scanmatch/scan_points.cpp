#include "facet/scanmatch/scan_points.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace facet::scanmatch {

void Validate(const ScanPointsConfig& config) {
  if (!(config.min_range_m >= 0.0))
    throw std::invalid_argument("ScanPointsConfig.min_range_m must be >= 0, got " + std::to_string(config.min_range_m));
  if (!(config.max_range_m > config.min_range_m))
    throw std::invalid_argument("ScanPointsConfig.max_range_m must be > min_range_m, got " +
                                std::to_string(config.max_range_m));
}

ScanPoints ToScanPoints(const LaserScan2D& scan, const ScanPointsConfig& config) {
  Validate(config);
  ScanPoints out;
  out.laser_origin_robot = {scan.laser_offset.x, scan.laser_offset.y};
  out.points_robot.reserve(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r <= 0.0) {
      ++out.dropped_invalid;
    } else if (r >= scan.max_range_m) {
      ++out.dropped_no_return;
    } else if (r < config.min_range_m || r > config.max_range_m) {
      ++out.dropped_range;
    } else {
      const double a = scan.BeamAngle(i);
      out.points_robot.push_back(scan.laser_offset * Eigen::Vector2d(r * std::cos(a), r * std::sin(a)));
    }
  }
  return out;
}

}  // namespace facet::scanmatch
