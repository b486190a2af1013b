#pragma once
/// \file CARMEN robot logs (read, plain or gzip): FLASER, ROBOTLASER1 and ODOM messages, PARAM
/// lines; other messages are counted and skipped. Also a writer of FLASER/ODOM logs for the
/// simulator.
///
/// FLASER n r1..rn x y θ odom_x odom_y odom_θ ipc_time host logger_time: n beams over 180°
/// starting at −90°, resolution π/n for n = 180 or 360 and π/(n−1) for n = 181 or 361 (CARMEN
/// convention); ranges ≥ the max range are no-returns. The max range is PARAM
/// robot_front_laser_max, else the saturation value of the log: the lowest value within 1 % of
/// the largest FLASER reading that recurs (≥ 3 times and ≥ 1/5000 of all readings), as no-returns
/// do (81.83, 81.91, 50, 51.05, 32.759 in real logs); when no value recurs, every reading counts. PARAM robot_frontlaser_offset gives FLASER scans their laser offset
/// along +x. ROBOTLASER1 carries its own start angle, fov, resolution, max range and laser pose
/// (its odometry_pose is its robot pose). Time stamps are the ipc_timestamp field.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "facet/core/laser_scan.hpp"
#include "facet/io/trajectory.hpp"

namespace facet::io {

/// Largest log (file, and text after decompression) the reader accepts: 1 GiB.
inline constexpr std::size_t kMaxCarmenBytes = std::size_t{1} << 30;

struct CarmenLog {
  std::vector<LaserScan2D> scans;
  std::vector<OdometryReading> odometry;
  std::map<std::string, std::string> params;  ///< PARAM name → value
  std::size_t skipped_messages = 0;           ///< lines of other message types
};

/// Reads a log; `.gz` (or gzip magic bytes) is decompressed with zlib. Throws IoError or
/// FormatError naming the file and line.
/// Neither the file nor its decompressed text may exceed kMaxCarmenBytes (IoError / FormatError).
CarmenLog ReadCarmenLog(const std::filesystem::path& path);
CarmenLog ParseCarmenLog(std::string_view text, const std::string& name);
/// Bytes of a log file in memory: gzip (by magic bytes) is inflated first, to at most
/// `max_text_bytes`.
CarmenLog DecodeCarmenLog(std::string_view bytes, const std::string& name,
                          std::size_t max_text_bytes = kMaxCarmenBytes);

/// Writes FLASER (+ ODOM) lines for the scans, atomically; gzip when the path ends in `.gz`.
/// Scans whose geometry FLASER cannot express (other beam counts or angles, a laser offset off
/// the x axis, a max range other than the log's) are written as ROBOTLASER1. Missing PARAMs
/// robot_front_laser_max / robot_frontlaser_offset are added from the first FLASER-shaped scan.
void WriteCarmenLog(const std::filesystem::path& path, const CarmenLog& log);
std::string EncodeCarmenLog(const CarmenLog& log);

/// The reference trajectory of a (corrected) log: each laser scan's robot pose at its ipc time
/// stamp, in the plane z = 0.
std::vector<StampedPose> ReferenceFromCarmen(const CarmenLog& log);

/// gzip helpers (zlib). DecompressGzip inflates streaming, concatenated members included, and
/// throws FormatError naming `name` (and the byte offset) for corrupt or truncated data or when
/// the output would exceed max_bytes (no zip bomb can exhaust memory).
bool IsGzip(std::string_view bytes);
std::string DecompressGzip(std::string_view bytes, const std::string& name,
                           std::size_t max_bytes = kMaxCarmenBytes);
std::string CompressGzip(std::string_view bytes);

}  // namespace facet::io
