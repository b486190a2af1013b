// 3DTK (slam6d) `.pose` (x y z [cm], rx ry rz [deg]) and `.frames` (column-major 4×4 per line).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <ostream>
#include <string>

#include "detail/text_cursor.hpp"
#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/threedtk.hpp"

namespace facet::io {
namespace {

/// Axis change 3DTK → Facet (without the cm → m scale): x = z', y = −x', z = y'. det = −1.
Eigen::Matrix3d AxisChange() {
  Eigen::Matrix3d c;
  c << 0, 0, 1, -1, 0, 0, 0, 1, 0;
  return c;
}

/// T' = C T C⁻¹ with C the axis change and cm → m (threedtk.hpp).
Pose3 FromThreeDtk(const Eigen::Matrix3d& r_3dtk, const Eigen::Vector3d& t_cm) {
  const Eigen::Matrix3d c = AxisChange();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = c * r_3dtk * c.transpose();
  m.topRightCorner<3, 1>() = c * t_cm / 100.0;
  return Pose3::FromMatrix(m);
}

void ToThreeDtk(const Pose3& pose, Eigen::Matrix3d& r_3dtk, Eigen::Vector3d& t_cm) {
  const Eigen::Matrix3d c = AxisChange();
  r_3dtk = c.transpose() * pose.rotation.normalized().toRotationMatrix() * c;
  t_cm = c.transpose() * pose.translation * 100.0;
}

/// slam6d's EulerToMatrix4: R = Rx(rx)·Ry(ry)·Rz(rz) (checked against the sample data: the
/// .pose of scan001/scan002 agrees with the last .frames line to < 1°, the other sign to ~2.7°).
Eigen::Matrix3d EulerToRotation(const Eigen::Vector3d& rad) {
  return (Eigen::AngleAxisd(rad.x(), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rad.z(), Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

Eigen::Vector3d RotationToEuler(const Eigen::Matrix3d& r) {
  // R = Rx(a)·Ry(b)·Rz(c): r02 = sin b, r12 = −sin a cos b, r22 = cos a cos b, r01 = −cos b sin c, r00 = cos
  // b cos c.
  const double b = std::asin(std::clamp(r(0, 2), -1.0, 1.0));
  if (std::abs(r(0, 2)) < 1.0 - 1e-12)
    return {std::atan2(-r(1, 2), r(2, 2)), b, std::atan2(-r(0, 1), r(0, 0))};
  // Gimbal lock: only a ± c is defined; put it all into a.
  return {std::atan2(r(2, 1), r(1, 1)), b, 0.0};
}

std::vector<double> ParseLineNumbers(const detail::TextCursor& cur, std::string_view line) {
  std::vector<double> out;
  for (std::string_view t : detail::SplitWhitespace(line)) {
    double v = 0.0;
    if (!detail::ParseDouble(t, v)) cur.FailLine("not a number: '" + std::string(t) + "'");
    if (!std::isfinite(v)) cur.FailLine("value is not finite: '" + std::string(t) + "'");
    out.push_back(v);
  }
  return out;
}

std::string Format(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

}  // namespace

Pose3 Parse3dtkPose(std::string_view bytes, const std::string& name) {
  detail::TextCursor cur(bytes, name);
  std::vector<double> v;
  while (!cur.AtEnd()) {
    const std::string_view line = cur.NextLine();
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first != std::string_view::npos && line[first] == '#') continue;
    const std::vector<double> nums = ParseLineNumbers(cur, line);
    if (v.size() + nums.size() > 6) cur.FailLine("a pose file holds 6 numbers (x y z rx ry rz), found more");
    v.insert(v.end(), nums.begin(), nums.end());
  }
  if (v.size() != 6)
    throw FormatError::AtLine(
        name, cur.last_line(),
        "a pose file holds 6 numbers (x y z rx ry rz), found " + std::to_string(v.size()));
  const double deg = std::numbers::pi / 180.0;
  return FromThreeDtk(EulerToRotation(Eigen::Vector3d(v[3], v[4], v[5]) * deg),
                      Eigen::Vector3d(v[0], v[1], v[2]));
}

Pose3 Read3dtkPose(const std::filesystem::path& path) {
  return Parse3dtkPose(ReadWholeFile(path), path.string());
}

void Write3dtkPose(const std::filesystem::path& path, const Pose3& pose) {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  ToThreeDtk(pose, r, t);
  const Eigen::Vector3d e = RotationToEuler(r) * (180.0 / std::numbers::pi);
  const std::string text = Format(t.x()) + " " + Format(t.y()) + " " + Format(t.z()) + "\n" + Format(e.x()) +
                           " " + Format(e.y()) + " " + Format(e.z()) + "\n";
  WriteFileAtomically(path, text);
}

std::vector<Pose3> Parse3dtkFrames(std::string_view bytes, const std::string& name) {
  detail::TextCursor cur(bytes, name);
  std::vector<Pose3> poses;
  while (!cur.AtEnd()) {
    const std::string_view line = cur.NextLine();
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || line[first] == '#') continue;
    const std::vector<double> v = ParseLineNumbers(cur, line);
    if (v.size() != 16 && v.size() != 17)
      cur.FailLine("a frames line holds 16 matrix entries and a type flag, found " +
                   std::to_string(v.size()) + " numbers");
    Eigen::Matrix4d m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = v[static_cast<std::size_t>(c * 4 + r)];  // column-major (OpenGL)
    if (m(3, 0) != 0.0 || m(3, 1) != 0.0 || m(3, 2) != 0.0 || m(3, 3) != 1.0)
      cur.FailLine("matrix is not rigid (last row must be 0 0 0 1)");
    const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
    if (!((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-2) ||
        !(r.determinant() > 0.0))
      cur.FailLine("rotation part is not a rotation matrix");
    poses.push_back(FromThreeDtk(r, m.topRightCorner<3, 1>()));
  }
  return poses;
}

std::vector<Pose3> Read3dtkFrames(const std::filesystem::path& path) {
  return Parse3dtkFrames(ReadWholeFile(path), path.string());
}

void Write3dtkFrames(const std::filesystem::path& path, const std::vector<Pose3>& poses) {
  std::string text;
  for (const Pose3& pose : poses) {
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    ToThreeDtk(pose, r, t);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = r;
    m.topRightCorner<3, 1>() = t;
    for (int c = 0; c < 4; ++c)
      for (int row = 0; row < 4; ++row) text += Format(m(row, c)) + " ";
    text += "1\n";  // slam6d's type flag; 1 = a registered (ICP) pose
  }
  WriteFileAtomically(path, text);
}

}  // namespace facet::io
