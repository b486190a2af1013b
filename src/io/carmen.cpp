// CARMEN log parser: FLASER, ROBOTLASER1, ODOM and PARAM lines (carmen.hpp).
#include "facet/io/carmen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include "detail/text_cursor.hpp"
#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"

namespace facet::io {
namespace {

using detail::TextCursor;
using Tokens = std::vector<std::string_view>;

double Number(const TextCursor& cur, const Tokens& t, std::size_t i, const char* what) {
  double v = 0.0;
  if (!detail::ParseDouble(t[i], v))
    cur.FailLine(std::string(what) + " is not a number: '" + std::string(t[i]) + "'");
  return v;
}

double Finite(const TextCursor& cur, const Tokens& t, std::size_t i, const char* what) {
  const double v = Number(cur, t, i, what);
  if (!std::isfinite(v)) cur.FailLine(std::string(what) + " is not finite: '" + std::string(t[i]) + "'");
  return v;
}

Pose2 PoseAt(const TextCursor& cur, const Tokens& t, std::size_t i, const char* what) {
  return {Finite(cur, t, i, what), Finite(cur, t, i + 1, what), Finite(cur, t, i + 2, what)};
}

/// A beam count at t[i] that the line can actually hold (checked before allocating).
std::size_t BeamCount(const TextCursor& cur, const Tokens& t, std::size_t i, std::size_t fields_after) {
  std::int64_t n = 0;
  if (!detail::ParseInt(t[i], n) || n < 0)
    cur.FailLine("beam count is not a non-negative integer: '" + std::string(t[i]) + "'");
  if (static_cast<std::uint64_t>(n) + i + 1 + fields_after > t.size())
    cur.FailLine("line declares " + std::to_string(n) + " readings but holds only " +
                 std::to_string(t.size()) + " fields");
  return static_cast<std::size_t>(n);
}

void NeedFields(const TextCursor& cur, const Tokens& t, std::size_t n, const char* message) {
  if (t.size() < n)
    cur.FailLine(std::string(message) + " needs at least " + std::to_string(n) + " fields, found " +
                 std::to_string(t.size()));
}

std::vector<float> Ranges(const TextCursor& cur, const Tokens& t, std::size_t first, std::size_t n) {
  std::vector<float> r(n);
  for (std::size_t k = 0; k < n; ++k) r[k] = static_cast<float>(Number(cur, t, first + k, "range reading"));
  return r;
}

/// FLASER n r1..rn x y θ odom_x odom_y odom_θ ipc_time [host logger_time]
LaserScan2D ParseFlaser(const TextCursor& cur, const Tokens& t) {
  NeedFields(cur, t, 2, "FLASER");
  const std::size_t n = BeamCount(cur, t, 1, 7);
  LaserScan2D s;
  s.ranges_m = Ranges(cur, t, 2, n);
  s.robot_pose = PoseAt(cur, t, 2 + n, "FLASER pose");
  s.odometry_pose = PoseAt(cur, t, 5 + n, "FLASER odometry pose");
  s.timestamp_s = Finite(cur, t, 8 + n, "FLASER time stamp");
  s.angle_min_rad = -std::numbers::pi / 2.0;
  s.angle_increment_rad = (n == 181 || n == 361) ? std::numbers::pi / static_cast<double>(n - 1)
                          : n > 0                ? std::numbers::pi / static_cast<double>(n)
                                                 : 0.0;
  return s;
}

/// ROBOTLASER1 type start fov res max_range accuracy remission_mode n r1..rn m e1..em laser_x
/// laser_y laser_θ robot_x robot_y robot_θ tv rv forward_safety side_safety turn_axis time ...
LaserScan2D ParseRobotLaser(const TextCursor& cur, const Tokens& t) {
  NeedFields(cur, t, 9, "ROBOTLASER1");
  LaserScan2D s;
  s.angle_min_rad = Finite(cur, t, 2, "ROBOTLASER1 start angle");
  s.angle_increment_rad = Finite(cur, t, 4, "ROBOTLASER1 angular resolution");
  s.max_range_m = Finite(cur, t, 5, "ROBOTLASER1 max range");
  const std::size_t n = BeamCount(cur, t, 8, 1);
  s.ranges_m = Ranges(cur, t, 9, n);
  const std::size_t m = BeamCount(cur, t, 9 + n, 12);
  const std::size_t after = 10 + n + m;
  const Pose2 laser = PoseAt(cur, t, after, "ROBOTLASER1 laser pose");
  s.robot_pose = PoseAt(cur, t, after + 3, "ROBOTLASER1 robot pose");
  s.odometry_pose = s.robot_pose;
  s.laser_offset = s.robot_pose.Inverse() * laser;
  s.timestamp_s = Finite(cur, t, after + 11, "ROBOTLASER1 time stamp");
  return s;
}

/// ODOM x y θ tv rv accel ipc_time [host logger_time]
OdometryReading ParseOdom(const TextCursor& cur, const Tokens& t) {
  NeedFields(cur, t, 8, "ODOM");
  OdometryReading o;
  o.pose = PoseAt(cur, t, 1, "ODOM pose");
  o.velocity_mps = Finite(cur, t, 4, "ODOM velocity");
  o.turn_rate_radps = Finite(cur, t, 5, "ODOM turn rate");
  o.timestamp_s = Finite(cur, t, 7, "ODOM time stamp");
  return o;
}

/// A PARAM value as a positive finite number, or a FormatError naming the parameter.
double ParamNumber(const std::map<std::string, std::string>& params, const std::string& key,
                   const std::string& name, bool positive) {
  double v = 0.0;
  const std::string& text = params.at(key);
  if (!detail::ParseDouble(text, v) || !std::isfinite(v) || (positive && !(v > 0.0)))
    throw FormatError::InFile(name, "PARAM " + key + " has an unusable value '" + text + "'");
  return v;
}

}  // namespace

CarmenLog ParseCarmenLog(std::string_view text, const std::string& name) {
  TextCursor cur(text, name);
  CarmenLog log;
  std::vector<bool> is_flaser;
  while (!cur.AtEnd()) {
    const std::string_view line = cur.NextLine();
    const Tokens t = detail::SplitWhitespace(line);
    if (t.empty() || t[0].front() == '#') continue;
    if (t[0] == "FLASER") {
      log.scans.push_back(ParseFlaser(cur, t));
      is_flaser.push_back(true);
    } else if (t[0] == "ROBOTLASER1") {
      log.scans.push_back(ParseRobotLaser(cur, t));
      is_flaser.push_back(false);
    } else if (t[0] == "ODOM") {
      log.odometry.push_back(ParseOdom(cur, t));
    } else if (t[0] == "PARAM") {
      NeedFields(cur, t, 3, "PARAM");
      log.params[std::string(t[1])] = std::string(t[2]);
    } else {
      ++log.skipped_messages;
    }
  }
  // FLASER carries no max range: PARAM robot_front_laser_max, else the saturation value of the
  // log. A saturated beam reports (nearly) the largest value of the log, again and again (81.83,
  // 81.91, 50, 51.05/51.1, 32.767 in real logs), so the readings within 1 % of the largest one
  // are no-returns when there are many of them; when there are only a few, they are real returns
  // and every reading counts.
  double max_range = 0.0;
  if (log.params.count("robot_front_laser_max") != 0) {
    max_range = ParamNumber(log.params, "robot_front_laser_max", name, true);
  } else {
    float largest = 0.0f;
    std::size_t readings = 0;
    for (std::size_t i = 0; i < log.scans.size(); ++i)
      if (is_flaser[i])
        for (float r : log.scans[i].ranges_m)
          if (std::isfinite(r)) {
            largest = std::max(largest, r);
            ++readings;
          }
    // Count each distinct value near the largest; a saturation value recurs, a real return near
    // the largest does not.
    const float band_start = 0.99f * largest;
    std::map<float, std::size_t> band;
    for (std::size_t i = 0; i < log.scans.size(); ++i)
      if (is_flaser[i])
        for (float r : log.scans[i].ranges_m)
          if (std::isfinite(r) && r >= band_start) ++band[r];
    const std::size_t kMinSaturated = std::max<std::size_t>(3, readings / 5000);
    max_range = std::nextafter(static_cast<double>(largest), std::numeric_limits<double>::infinity());
    for (const auto& [value, count] : band)
      if (count >= kMinSaturated) {
        max_range = value;
        break;
      }
  }
  const double offset_x = log.params.count("robot_frontlaser_offset") != 0
                              ? ParamNumber(log.params, "robot_frontlaser_offset", name, false)
                              : 0.0;
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    if (!is_flaser[i]) continue;
    log.scans[i].max_range_m = max_range;
    log.scans[i].laser_offset = Pose2(offset_x, 0.0, 0.0);
  }
  return log;
}

CarmenLog DecodeCarmenLog(std::string_view bytes, const std::string& name, std::size_t max_text_bytes) {
  if (IsGzip(bytes)) return ParseCarmenLog(DecompressGzip(bytes, name, max_text_bytes), name);
  return ParseCarmenLog(bytes, name);
}

CarmenLog ReadCarmenLog(const std::filesystem::path& path) {
  return DecodeCarmenLog(ReadWholeFile(path, kMaxCarmenBytes), path.string(), kMaxCarmenBytes);
}

}  // namespace facet::io
