#pragma once
/// \file The laser scans of a CARMEN log, ready for mapping: scans whose time stamp goes back
/// in time are skipped (counted), scans without beams are kept but have no points (counted),
/// and each scan's dropped readings (no return, NaN / non-positive, out of range) are summed.
#include <cstddef>
#include <vector>

#include "facet/core/pose.hpp"
#include "facet/io/carmen.hpp"
#include "facet/scanmatch/scan_points.hpp"

namespace facet::scanmatch {

struct LogScans {
  std::vector<ScanPoints> scans;
  std::vector<double> times_s;        ///< ipc time stamps as in the log
  std::vector<Pose2> odometry;        ///< the log's odometry pose of each scan
  std::vector<Pose2> robot_poses;     ///< the log's (corrected) robot pose of each scan
  std::size_t skipped_backwards = 0;  ///< scans older than the previous kept scan
  std::size_t empty_scans = 0;        ///< scans with no beams or no usable reading
  std::size_t dropped_no_return = 0;
  std::size_t dropped_invalid = 0;
  std::size_t dropped_range = 0;
};

LogScans PrepareLogScans(const io::CarmenLog& log, const ScanPointsConfig& config = {});

}  // namespace facet::scanmatch
