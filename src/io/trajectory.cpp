#include "facet/io/trajectory.hpp"

#include <cmath>
#include <sstream>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"

namespace facet::io {

std::vector<StampedPose> ParseTumTrajectory(std::string_view text, const std::string& name) {
  std::vector<StampedPose> out;
  std::size_t line_number = 0;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    const std::string line(text.substr(begin, end - begin));
    begin = end + 1;
    ++line_number;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream in(line);
    double v[8];
    for (double& x : v)
      if (!(in >> x)) throw FormatError::AtLine(name, line_number, "expected 8 numbers: t tx ty tz qx qy qz qw");
    std::string rest;
    if (in >> rest) throw FormatError::AtLine(name, line_number, "more than 8 values on the line");
    for (double x : v)
      if (!std::isfinite(x)) throw FormatError::AtLine(name, line_number, "a value is not finite");
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw FormatError::AtLine(name, line_number, "the quaternion is not of unit length");
    q.normalize();
    out.push_back({v[0], Pose3(q, Eigen::Vector3d(v[1], v[2], v[3]))});
  }
  return out;
}

std::vector<StampedPose> ReadTumTrajectory(const std::filesystem::path& path) {
  return ParseTumTrajectory(ReadWholeFile(path, 1ull << 30), path.string());
}

std::string EncodeTumTrajectory(const std::vector<StampedPose>& poses) {
  std::ostringstream out;
  out.precision(9);
  for (const StampedPose& p : poses) {
    const Eigen::Quaterniond& q = p.pose.rotation;
    const Eigen::Vector3d& t = p.pose.translation;
    out << p.time_s << ' ' << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z()
        << ' ' << q.w() << '\n';
  }
  return out.str();
}

void WriteTumTrajectory(const std::filesystem::path& path, const std::vector<StampedPose>& poses) {
  WriteFileAtomically(path, EncodeTumTrajectory(poses));
}

}  // namespace facet::io
