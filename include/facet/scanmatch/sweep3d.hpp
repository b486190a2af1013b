#pragma once
/// \file 3D from a moving robot (seed 001 §2.3): the scans of a second, upward-pointing 2D laser
/// placed in the world with the horizontal laser's estimated poses, as an organized cloud (one
/// row per upward scan, one column per beam), and the raw mesh of that sweep, in which
/// consecutive points are joined only when they are close, so that doorways and other depth
/// jumps stay open.
///
/// The robot frame in 3D: x forward, y left, z up, at floor level below the 2D pose. The default
/// mount puts the upward laser 0.3 m above the floor, its scan plane the robot's y–z plane
/// (across the direction of travel): beam angle −90° points right (−y), 0° up (+z), +90° left.
#include <cstddef>
#include <vector>

#include "facet/core/laser_scan.hpp"
#include "facet/core/mesh.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"

namespace facet::scanmatch {

/// T_robot_laser of the default upward mount (see the file comment).
Pose3 DefaultUpwardLaserMount();

struct SweepConfig {
  Pose3 T_robot_laser = DefaultUpwardLaserMount();
  double min_range_m = 0.05;     ///< [m], >= 0, shorter readings are dropped
  double max_range_m = 30.0;     ///< [m], > min_range_m, longer returns are dropped
  double max_time_gap_s = 0.5;   ///< [s], > 0, an upward scan this far from both neighbouring poses is dropped
  /// Raw mesh: an edge joins two points only when it is at most max_edge_m +
  /// max_edge_relative × the nearer point's range from its laser.
  double max_edge_m = 0.05;      ///< [m], >= 0
  double max_edge_relative = 0.1;  ///< [-], >= 0
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const SweepConfig& config);

struct SweepCloud {
  PointCloud cloud;            ///< organized, world frame ("world"); NaN for no return / dropped readings
  std::vector<float> range_m;  ///< per point, its range from the laser (0 where invalid)
  std::vector<double> times_s; ///< per row, the upward scan's time stamp
  std::size_t dropped_time = 0;   ///< upward scans outside the poses' time span (± max_time_gap_s)
  std::size_t dropped_shape = 0;  ///< upward scans whose beam count differs from the first kept one
  std::size_t dropped_readings = 0;  ///< no return, NaN / non-positive or out-of-range readings
};

/// Places each upward scan with the pose interpolated (linearly, shortest angle) at its time
/// stamp between `pose_times_s` (ascending, one per pose). Throws std::invalid_argument when
/// the sizes differ.
SweepCloud PlaceSweep(const std::vector<LaserScan2D>& upward, const std::vector<double>& pose_times_s,
                      const std::vector<Pose2>& poses, const SweepConfig& config = {});

/// Triangles over each 2×2 block of neighbouring points (beam b, b+1 of rows k, k+1) whose
/// edges are all short (SweepConfig); a block with one point missing gives one triangle. The
/// vertices are the valid points, in index order.
TriangleMesh MeshSweep(const SweepCloud& sweep, const SweepConfig& config = {});

}  // namespace facet::scanmatch
