// CARMEN log writer: PARAM, FLASER (or ROBOTLASER1 for scans FLASER cannot describe) and ODOM.
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "facet/io/atomic_file.hpp"
#include "facet/io/carmen.hpp"

namespace facet::io {
namespace {

void Put(std::string& line, double v) {
  char buf[32];
  line.push_back(' ');
  if (std::isnan(v)) {
    line += "nan";
    return;
  }
  if (std::isinf(v)) {
    line += v > 0 ? "inf" : "-inf";
    return;
  }
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  line.append(buf, r.ptr);
}

void PutRanges(std::string& line, const std::vector<float>& ranges) {
  for (float r : ranges) Put(line, static_cast<double>(r));  // float → double is exact; shortest text
}

void PutPose(std::string& line, const Pose2& p) {
  Put(line, p.x);
  Put(line, p.y);
  Put(line, p.theta);
}

/// True when FLASER's implied geometry (−90°, π/n or π/(n−1)) is this scan's.
bool FlaserGeometry(const LaserScan2D& s) {
  const std::size_t n = s.size();
  if (n != 180 && n != 181 && n != 360 && n != 361) return false;
  const double inc = std::numbers::pi / static_cast<double>((n == 181 || n == 361) ? n - 1 : n);
  return std::abs(s.angle_min_rad + std::numbers::pi / 2.0) < 1e-9 &&
         std::abs(s.angle_increment_rad - inc) < 1e-12;
}

bool SamePose(const Pose2& a, const Pose2& b) { return a.x == b.x && a.y == b.y && a.theta == b.theta; }

}  // namespace

std::string EncodeCarmenLog(const CarmenLog& log) {
  std::map<std::string, std::string> params = log.params;
  // FLASER lines rely on two PARAMs; take them from the first FLASER-shaped scan when absent.
  double max_range = std::nan("");
  double offset_x = 0.0;
  for (const LaserScan2D& s : log.scans) {
    if (!FlaserGeometry(s) || s.laser_offset.y != 0.0 || s.laser_offset.theta != 0.0) continue;
    char buf[32];
    if (params.count("robot_front_laser_max") == 0) {
      const auto r = std::to_chars(buf, buf + sizeof(buf), s.max_range_m);
      params["robot_front_laser_max"] = std::string(buf, r.ptr);
    }
    if (params.count("robot_frontlaser_offset") == 0) {
      const auto r = std::to_chars(buf, buf + sizeof(buf), s.laser_offset.x);
      params["robot_frontlaser_offset"] = std::string(buf, r.ptr);
    }
    break;
  }
  double v = 0.0;
  if (auto it = params.find("robot_front_laser_max"); it != params.end())
    if (std::from_chars(it->second.data(), it->second.data() + it->second.size(), v).ec == std::errc())
      max_range = v;
  if (auto it = params.find("robot_frontlaser_offset"); it != params.end())
    if (std::from_chars(it->second.data(), it->second.data() + it->second.size(), v).ec == std::errc())
      offset_x = v;

  std::string text = "# CARMEN log written by Facet\n# message formats: PARAM ODOM FLASER ROBOTLASER1\n";
  for (const auto& [key, value] : params) {
    if (key.empty() || value.empty() || key.find_first_of(" \t\r\n") != std::string::npos ||
        value.find_first_of(" \t\r\n") != std::string::npos)
      throw std::invalid_argument("WriteCarmenLog: PARAM '" + key + "' = '" + value +
                                  "' is empty or has whitespace");
    text += "PARAM " + key + " " + value + " nohost 0\n";
  }
  std::size_t next_odom = 0;
  std::string line;
  auto emit_odom = [&](const OdometryReading& o) {
    line = "ODOM";
    PutPose(line, o.pose);
    Put(line, o.velocity_mps);
    Put(line, o.turn_rate_radps);
    Put(line, 0.0);
    Put(line, o.timestamp_s);
    line += " nohost";
    Put(line, o.timestamp_s);
    text += line + "\n";
  };
  for (const LaserScan2D& s : log.scans) {
    while (next_odom < log.odometry.size() && log.odometry[next_odom].timestamp_s < s.timestamp_s)
      emit_odom(log.odometry[next_odom++]);
    const bool flaser =
        FlaserGeometry(s) && s.max_range_m == max_range && SamePose(s.laser_offset, Pose2(offset_x, 0, 0));
    if (flaser) {
      line = "FLASER " + std::to_string(s.size());
      PutRanges(line, s.ranges_m);
      PutPose(line, s.robot_pose);
      PutPose(line, s.odometry_pose);
    } else {
      line = "ROBOTLASER1 0";
      Put(line, s.angle_min_rad);
      Put(line, s.angle_increment_rad * static_cast<double>(s.size() > 0 ? s.size() - 1 : 0));
      Put(line, s.angle_increment_rad);
      Put(line, s.max_range_m);
      line += " 0.01 0 " + std::to_string(s.size());
      PutRanges(line, s.ranges_m);
      line += " 0";
      PutPose(line, s.robot_pose * s.laser_offset);
      PutPose(line, s.robot_pose);
      line += " 0 0 0 0 0";
    }
    Put(line, s.timestamp_s);
    line += " nohost";
    Put(line, s.timestamp_s);
    text += line + "\n";
  }
  while (next_odom < log.odometry.size()) emit_odom(log.odometry[next_odom++]);
  return text;
}

void WriteCarmenLog(const std::filesystem::path& path, const CarmenLog& log) {
  const std::string text = EncodeCarmenLog(log);
  const std::string ext = path.extension().string();
  WriteFileAtomically(path, ext == ".gz" || ext == ".GZ" ? CompressGzip(text) : text);
}

}  // namespace facet::io
