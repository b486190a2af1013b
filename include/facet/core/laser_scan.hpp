#pragma once
/// \file One 2D laser scan (seed 001 §2): ranges over a fan of evenly spaced beams, with the
/// robot pose at the time of the scan (from odometry or a corrected log).
#include <cstdint>
#include <vector>

#include "facet/core/pose.hpp"

namespace facet {

struct LaserScan2D {
  double timestamp_s = 0.0;        ///< [s]
  double angle_min_rad = 0.0;      ///< [rad] bearing of beam 0 in the laser frame (CCW from +x)
  double angle_increment_rad = 0.0;///< [rad] between consecutive beams
  double max_range_m = 0.0;        ///< [m] readings ≥ this are "no return"
  std::vector<float> ranges_m;     ///< [m] one per beam
  Pose2 robot_pose;                ///< world ← robot (corrected or estimated)
  Pose2 odometry_pose;             ///< world ← robot as the odometry reported it
  Pose2 laser_offset;              ///< robot ← laser

  std::size_t size() const { return ranges_m.size(); }
  double BeamAngle(std::size_t i) const { return angle_min_rad + angle_increment_rad * static_cast<double>(i); }
  bool IsReturn(std::size_t i) const { return ranges_m[i] > 0.0f && ranges_m[i] < max_range_m; }
};

/// Odometry reading between scans.
struct OdometryReading {
  double timestamp_s = 0.0;
  Pose2 pose;                  ///< world ← robot
  double velocity_mps = 0.0;   ///< [m/s] translational
  double turn_rate_radps = 0.0;///< [rad/s]
};

}  // namespace facet
