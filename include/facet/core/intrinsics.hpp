#pragma once
/// \file Pinhole camera with radial/tangential (Brown–Conrady) distortion, the model behind seed
/// 004 eq. 5–6: camera constant (focal length) f, principal point (x_h, y_h), distortion k1..k3,
/// p1, p2. Camera frame: x right, y down, z forward (optical axis); pixel (u, v) = (column, row).
#include <Eigen/Core>
#include <cstdint>
#include <optional>

namespace facet {

struct CameraIntrinsics {
  std::uint32_t width = 0;   ///< [px], > 0
  std::uint32_t height = 0;  ///< [px], > 0
  double fx = 0.0;           ///< [px], focal length along u, > 0
  double fy = 0.0;           ///< [px], focal length along v, > 0
  double cx = 0.0;           ///< [px], principal point column
  double cy = 0.0;           ///< [px], principal point row
  double k1 = 0.0, k2 = 0.0, k3 = 0.0;  ///< radial distortion coefficients [-]
  double p1 = 0.0, p2 = 0.0;            ///< tangential distortion coefficients [-]

  /// Ideal pinhole intrinsics for a W×H image with the given full fields of view [rad].
  static CameraIntrinsics FromFieldOfView(std::uint32_t width, std::uint32_t height,
                                          double horizontal_fov_rad, double vertical_fov_rad);

  bool HasDistortion() const { return k1 != 0 || k2 != 0 || k3 != 0 || p1 != 0 || p2 != 0; }

  /// Applies the distortion to normalized coordinates (x/z, y/z).
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalized) const;
  /// Inverts Distort by fixed-point iteration (converges for the moderate distortion of real
  /// lenses; stops after 20 iterations or a change below 1e-12).
  Eigen::Vector2d Undistort(const Eigen::Vector2d& distorted) const;

  /// Projects a point of the camera frame to a pixel; nullopt when z <= 0.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_camera) const;
  /// Unit-free ray (x, y, 1) through pixel (u, v): multiply by a depth z [m] to get the point.
  Eigen::Vector3d RayThroughPixel(double u, double v) const;
  /// Point at depth z [m] along the optical axis (depth cameras, 16-bit depth images).
  Eigen::Vector3d BackProjectDepth(double u, double v, double depth_m) const;
  /// Point at radial distance D [m] from the projection centre (ToF cameras, seed 004 eq. 6).
  Eigen::Vector3d BackProjectRange(double u, double v, double range_m) const;
};

/// Throws std::invalid_argument naming the field when an intrinsic is out of range.
void Validate(const CameraIntrinsics& intrinsics);

}  // namespace facet
