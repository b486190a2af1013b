#include "facet/core/pose.hpp"

#include <cmath>
#include <numbers>

namespace facet {

double WrapAngle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

Pose2::Pose2(double x_m, double y_m, double theta_rad) : x(x_m), y(y_m), theta(WrapAngle(theta_rad)) {}

Pose2 Pose2::operator*(const Pose2& o) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * o.x - s * o.y, y + s * o.x + c * o.y, theta + o.theta};
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
}

Pose2 Pose2::Inverse() const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {-c * x - s * y, s * x - c * y, -theta};
}

Eigen::Matrix3d Pose2::Matrix() const {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d m;
  m << c, -s, x, s, c, y, 0, 0, 1;
  return m;
}

Pose3::Pose3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : rotation(q.normalized()), translation(t) {}

Pose3 Pose3::FromMatrix(const Eigen::Matrix4d& m) {
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  // Project onto SO(3) so that slightly non-orthonormal input (text files) stays a rotation.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d rot = svd.matrixU() * svd.matrixV().transpose();
  if (rot.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) *= -1.0;
    rot = u * svd.matrixV().transpose();
  }
  return {Eigen::Quaterniond(rot), m.topRightCorner<3, 1>()};
}

Pose3 Pose3::FromPose2(const Pose2& p) {
  return {Eigen::Quaterniond(Eigen::AngleAxisd(p.theta, Eigen::Vector3d::UnitZ())),
          Eigen::Vector3d(p.x, p.y, 0.0)};
}

Pose3 Pose3::operator*(const Pose3& o) const {
  return {rotation * o.rotation, rotation * o.translation + translation};
}

Eigen::Vector3d Pose3::operator*(const Eigen::Vector3d& p) const { return rotation * p + translation; }

Pose3 Pose3::Inverse() const {
  const Eigen::Quaterniond inv = rotation.conjugate();
  return {inv, -(inv * translation)};
}

Eigen::Matrix4d Pose3::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation.toRotationMatrix();
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Eigen::Isometry3d Pose3::Isometry() const { return Eigen::Isometry3d(Matrix()); }

double RotationAngleBetween(const Pose3& a, const Pose3& b) {
  return Eigen::AngleAxisd(a.rotation.conjugate() * b.rotation).angle();
}

double TranslationDistanceBetween(const Pose3& a, const Pose3& b) {
  return (a.translation - b.translation).norm();
}

}  // namespace facet
