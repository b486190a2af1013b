#pragma once
/// \file Wheel odometry of a simulated robot: the true planar motion between consecutive poses,
/// corrupted per step and integrated, so that the error accumulates like real odometry drift
/// (the input that seed 001's scan matching corrects).
#include <cstdint>
#include <vector>

#include "facet/core/laser_scan.hpp"
#include "facet/core/pose.hpp"

namespace facet::sensor {

/// Odometry error as a random walk in the distance driven and the angle turned: each step's noise
/// VARIANCE is proportional to its length d and its turn |Δθ| (not its σ), so the error
/// accumulated over a path does not depend on how finely the path is cut into steps — real wheel
/// odometry does not get more precise per metre because the laser fires more often. Per step,
/// dx and dy each get σ = translation_sigma_m_per_sqrt_m · √d, and dθ gets
/// σ² = (rotation_sigma_rad_per_sqrt_m)² · d + (rotation_sigma_rad_per_sqrt_rad)² · |Δθ|.
/// A 1 m straight step (or a 1 rad turn on the spot) has the σ of the earlier per-step model
/// σ ∝ d (0.02 m, 0.01 rad; 0.02 rad); over L metres of path the σ of each axis is 0.02 · √L m.
struct OdometryNoiseConfig {
  double translation_sigma_m_per_sqrt_m = 0.02;    ///< [m/√m], >= 0: σ of a step's dx, dy = this · √d
  double rotation_sigma_rad_per_sqrt_m = 0.01;     ///< [rad/√m], >= 0: dθ's variance term (this² · d)
  double rotation_sigma_rad_per_sqrt_rad = 0.02;   ///< [rad/√rad], >= 0: dθ's variance term (this² · |Δθ|)
};

/// σ of one step of the model: each of dx, dy [m], and dθ [rad].
struct OdometryStepSigma {
  double translation_m = 0.0;
  double rotation_rad = 0.0;
};

/// The σ of `step` (robot frame of the previous pose) under `config` (not validated here).
OdometryStepSigma StepSigma(const OdometryNoiseConfig& config, const Pose2& step);

/// `config` with all three coefficients multiplied by `factor` (>= 0): every σ scales by it.
OdometryNoiseConfig Scaled(OdometryNoiseConfig config, double factor);

/// Throws std::invalid_argument naming the field and value.
void Validate(const OdometryNoiseConfig& config);

/// Odometry readings for the true poses `truth` taken at `timestamps_s` (same length): reading 0
/// equals truth[0]; each later reading composes the previous one with the true relative motion
/// plus Gaussian noise of σ StepSigma(config, step) (std::mt19937_64 seeded with `seed`). Velocities are the noisy step
/// length and turn over the time step (0 for the first reading or a zero time step).
std::vector<OdometryReading> SimulateOdometry(const std::vector<Pose2>& truth,
                                              const std::vector<double>& timestamps_s,
                                              const OdometryNoiseConfig& config, std::uint64_t seed);

/// The planar pose (x, y, yaw of the body x axis) of a 3D pose.
Pose2 PlanarPose(const Pose3& pose);

}  // namespace facet::sensor
