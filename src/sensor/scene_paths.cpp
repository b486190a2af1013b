#include <algorithm>
#include <cmath>
#include <numbers>

#include "facet/sensor/scenes.hpp"

namespace facet::sensor {

Pose3 CameraPose(const Pose3& T_world_body) {
  Eigen::Matrix3d R_body_camera;
  // Columns: camera x (right) = −body y, camera y (down) = −body z, camera z (forward) = body x.
  R_body_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return T_world_body * Pose3(Eigen::Quaterniond(R_body_camera), Eigen::Vector3d::Zero());
}

std::vector<Pose3> SwayPath(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double sway_m,
                            double sway_periods, double pitch_rad, std::size_t frames, double max_step_m) {
  std::vector<Pose3> poses;
  poses.reserve(frames);
  const Eigen::Vector3d along = end - start;
  Eigen::Vector3d horizontal(along.x(), along.y(), 0.0);
  if (horizontal.norm() < 1e-12) horizontal = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(horizontal.normalized());
  const double omega = 2.0 * std::numbers::pi * sway_periods;
  double ds = frames > 1 ? 1.0 / static_cast<double>(frames - 1) : 0.0;
  if (along.norm() > 0.0 && max_step_m > 0.0) ds = std::min(ds, max_step_m / along.norm());
  for (std::size_t i = 0; i < frames; ++i) {
    const double s = ds * static_cast<double>(i);
    // Lateral offset sway·(1 − cos ωs): zero, with zero slope, at the start (frame 0 looks along the line).
    const Eigen::Vector3d position = start + s * along + sway_m * (1.0 - std::cos(omega * s)) * left;
    const Eigen::Vector3d tangent = along + sway_m * omega * std::sin(omega * s) * left;
    const double yaw = std::atan2(tangent.y(), tangent.x());
    const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) *
                                 Eigen::Quaterniond(Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()));
    poses.emplace_back(q, position);
  }
  return poses;
}

std::vector<Pose3> ThreeWallsPath(const ThreeWallsConfig& c, std::size_t frames) {
  Validate(c);
  return SwayPath(Eigen::Vector3d::Zero(), Eigen::Vector3d(c.travel_m, 0, 0), 0.05 * c.travel_m, 0.5, 0.0,
                  frames, c.max_step_m);
}

std::vector<Pose3> RoomPath(const RoomConfig& c, std::size_t frames) {
  Validate(c);
  return SwayPath(Eigen::Vector3d(1.0, 0.5 * c.width_m, c.sensor_height_m),
                  Eigen::Vector3d(c.length_m - 1.5, 0.5 * c.width_m, c.sensor_height_m), -0.25, 1.0, 0.0,
                  frames, c.max_step_m);
}

std::vector<Pose3> CorridorPath(const CorridorConfig& c, std::size_t frames) {
  Validate(c);
  return SwayPath(Eigen::Vector3d(1.0, 0.0, c.sensor_height_m),
                  Eigen::Vector3d(c.length_m - 3.0, 0.0, c.sensor_height_m), 0.2, 1.5, 0.0, frames,
                  c.max_step_m);
}

std::vector<Pose3> FieldRowsPath(const FieldRowsConfig& c, std::size_t frames) {
  Validate(c);
  // Between the two middle rows (on a row gap for an even count, beside the middle row if odd).
  const double y = c.rows % 2 == 0 ? 0.0 : 0.5 * c.row_spacing_m;
  const double z0 = FieldGroundHeight(c, 0.5, y) + c.sensor_height_m;
  const double x_end = std::max(1.0, c.row_length_m - 3.0);
  return SwayPath(Eigen::Vector3d(0.5, y, z0), Eigen::Vector3d(x_end, y, z0), 0.05, 2.0,
                  c.sensor_pitch_deg * std::numbers::pi / 180.0, frames, c.max_step_m);
}

}  // namespace facet::sensor
