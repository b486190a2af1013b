#pragma once
/// \file Rigid transforms in 2D and 3D. Naming convention: `T_a_b` maps points given in frame b
/// into frame a (p_a = T_a_b * p_b); composition T_a_c = T_a_b * T_b_c.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace facet {

/// A 2D pose (x, y, theta): [m], [m], [rad], theta in (-pi, pi].
struct Pose2 {
  double x = 0.0;      ///< [m]
  double y = 0.0;      ///< [m]
  double theta = 0.0;  ///< [rad], heading, counter-clockwise from +x

  Pose2() = default;
  Pose2(double x_m, double y_m, double theta_rad);

  Pose2 operator*(const Pose2& other) const;    ///< composition: this ∘ other
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const;
  Pose2 Inverse() const;
  Eigen::Matrix3d Matrix() const;  ///< homogeneous 3×3
};

/// Wraps an angle to (-pi, pi].
double WrapAngle(double angle_rad);

/// A 3D rigid transform: unit quaternion rotation and translation [m].
struct Pose3 {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< [m]

  Pose3() = default;
  Pose3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t);
  static Pose3 FromMatrix(const Eigen::Matrix4d& m);  ///< rotation part is re-orthonormalised
  static Pose3 FromPose2(const Pose2& p);             ///< z = 0, rotation about +z

  Pose3 operator*(const Pose3& other) const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const;
  Pose3 Inverse() const;
  Eigen::Matrix4d Matrix() const;
  Eigen::Isometry3d Isometry() const;
};

/// Rotation angle of a relative pose [rad] and translation distance [m] between a and b.
double RotationAngleBetween(const Pose3& a, const Pose3& b);
double TranslationDistanceBetween(const Pose3& a, const Pose3& b);

}  // namespace facet
