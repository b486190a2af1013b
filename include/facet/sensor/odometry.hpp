#pragma once
/// \file Wheel odometry of a simulated robot: the true planar motion between consecutive poses,
/// corrupted per step and integrated, so that the error accumulates like real odometry drift
/// (the input that seed 001's scan matching corrects).
#include <cstdint>
#include <vector>

#include "facet/core/laser_scan.hpp"
#include "facet/core/pose.hpp"

namespace facet::sensor {

struct OdometryNoiseConfig {
  double translation_sigma_per_m = 0.02;   ///< [m/m], >= 0, σ of each step's dx, dy per metre driven
  double rotation_sigma_rad_per_m = 0.01;  ///< [rad/m], >= 0, σ of dθ per metre driven
  double rotation_sigma_per_rad = 0.02;    ///< [rad/rad], >= 0, σ of dθ per radian turned
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const OdometryNoiseConfig& config);

/// Odometry readings for the true poses `truth` taken at `timestamps_s` (same length): reading 0
/// equals truth[0]; each later reading composes the previous one with the true relative motion
/// plus Gaussian noise (std::mt19937_64 seeded with `seed`). Velocities are the noisy step
/// length and turn over the time step (0 for the first reading or a zero time step).
std::vector<OdometryReading> SimulateOdometry(const std::vector<Pose2>& truth,
                                              const std::vector<double>& timestamps_s,
                                              const OdometryNoiseConfig& config, std::uint64_t seed);

/// The planar pose (x, y, yaw of the body x axis) of a 3D pose.
Pose2 PlanarPose(const Pose3& pose);

}  // namespace facet::sensor
