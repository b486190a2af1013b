#pragma once
/// \file CARMEN robot logs (read, plain or gzip): FLASER, ROBOTLASER1 and ODOM messages, PARAM
/// lines; other messages are counted and skipped. Also a writer of FLASER/ODOM logs for the
/// simulator.
///
/// FLASER n r1..rn x y θ odom_x odom_y odom_θ ipc_time host logger_time: n beams over 180°
/// starting at −90°, resolution π/n for n = 180 or 360 and π/(n−1) for n = 181 or 361 (CARMEN
/// convention); ranges ≥ the max range (PARAM robot_front_laser_max, else 81.9/50 by value) are
/// no-returns. ROBOTLASER1 carries its own start angle, fov, resolution, max range and laser pose.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "facet/core/laser_scan.hpp"

namespace facet::io {

struct CarmenLog {
  std::vector<LaserScan2D> scans;
  std::vector<OdometryReading> odometry;
  std::map<std::string, std::string> params;  ///< PARAM name → value
  std::size_t skipped_messages = 0;           ///< lines of other message types
};

/// Reads a log; `.gz` (or gzip magic bytes) is decompressed with zlib. Throws IoError or
/// FormatError naming the file and line.
CarmenLog ReadCarmenLog(const std::filesystem::path& path);
CarmenLog ParseCarmenLog(std::string_view text, const std::string& name);

/// Writes FLASER (+ ODOM) lines for the scans, atomically; gzip when the path ends in `.gz`.
void WriteCarmenLog(const std::filesystem::path& path, const CarmenLog& log);

}  // namespace facet::io
