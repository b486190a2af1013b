#pragma once
/// \file The returns of a 2D laser scan as points in the robot frame (seed 001 §2.1): no-return
/// readings (≥ the max range), non-positive and non-finite ranges are dropped, as the CARMEN
/// provenance notes ask.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "facet/core/laser_scan.hpp"

namespace facet::scanmatch {

struct ScanPointsConfig {
  double min_range_m = 0.05;  ///< [m], >= 0, shorter readings are dropped (robot body)
  double max_range_m = 30.0;  ///< [m], > min_range_m, longer returns are dropped (sparse, noisy)
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const ScanPointsConfig& config);

struct ScanPoints {
  std::vector<Eigen::Vector2d> points_robot;  ///< [m] returns in the robot frame (laser offset applied)
  Eigen::Vector2d laser_origin_robot = Eigen::Vector2d::Zero();  ///< [m] laser position in the robot frame
  std::size_t dropped_no_return = 0;  ///< readings ≥ the scan's max range
  std::size_t dropped_invalid = 0;    ///< NaN, infinite or ≤ 0 readings
  std::size_t dropped_range = 0;      ///< outside [min_range_m, max_range_m]
};

ScanPoints ToScanPoints(const LaserScan2D& scan, const ScanPointsConfig& config = {});

}  // namespace facet::scanmatch
