#pragma once
/// \file Incremental mapping (seed 001 §2.2): each scan is aligned on the likelihood field of a
/// local map made of the most recent key scans, starting from a motion prior: the odometry
/// increment when odometry is given, otherwise the previous step's motion (constant velocity).
/// A match whose mean field score stays below min_score is not trusted: the prior is kept and
/// the scan is counted as a fallback.
///
/// The match is a MAP estimate (scan_match.hpp) whose prior is a Kalman prediction: the previous
/// pose's covariance P carried through the step (P' = F P Fᵀ + Q), Q the odometry noise model of
/// this step (MotionNoise: σ grows with the distance driven and the angle turned, the model
/// `facet scanmatch --odometry noisy` draws from); after the match P = (P'⁻¹ + I_match)⁻¹, I_match
/// the match's information. So short, precise odometry steps (a densely sampled log) are
/// trusted more than the field, long ones less.
#include <cstddef>
#include <vector>

#include "facet/core/pose.hpp"
#include "facet/scanmatch/likelihood_field.hpp"
#include "facet/scanmatch/scan_match.hpp"
#include "facet/scanmatch/scan_points.hpp"
#include "facet/sensor/odometry.hpp"

namespace facet::scanmatch {

/// σ of one odometry step (each of dx, dy in the robot frame, and dθ): sensor::StepSigma of
/// `odometry`, the model `facet scanmatch --odometry noisy` draws from (variance ∝ the step's length
/// and turn, so that the prior's covariance over a path does not depend on how densely the log
/// samples it); at least min_sigma_m / min_sigma_rad (a standing robot). Without odometry
/// (constant-velocity prior) the step's σ is no_odometry_sigma_m / no_odometry_sigma_rad.
struct MotionNoise {
  sensor::OdometryNoiseConfig odometry;  ///< per-step model: 0.02 m/√m, 0.01 rad/√m, 0.02 rad/√rad
  double min_sigma_m = 0.001;            ///< [m], > 0
  double min_sigma_rad = 0.001;          ///< [rad], > 0
  double no_odometry_sigma_m = 0.05;     ///< [m], > 0
  double no_odometry_sigma_rad = 0.05;   ///< [rad], > 0
};

struct MappingConfig {
  LikelihoodFieldConfig field;        ///< finest level of the local map's pyramid
  MatchConfig match;                  ///< the match (its prior sigmas are ignored: `motion` gives the prior)
  MotionNoise motion;                 ///< the motion prior's noise model
  int pyramid_levels = 4;             ///< [-], 1..8 (coarsest: 2^(levels−1) × the finest cell)
  std::size_t local_map_scans = 10;   ///< [-], >= 1, key scans in the local map
  double key_scan_distance_m = 0.3;   ///< [m], >= 0, travel that makes a scan a new key scan
  double key_scan_angle_rad = 0.2;    ///< [rad], >= 0, turn that makes a scan a new key scan
  double min_score = 0.3;             ///< [-], [0, 1], matches scoring below keep the prior
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const MappingConfig& config);

struct MappingResult {
  std::vector<Pose2> poses;        ///< world ← robot, one per scan
  std::size_t matched = 0;         ///< scans aligned on the local map
  std::size_t fallbacks = 0;       ///< scans whose match was not trusted (prior kept)
  std::size_t empty_scans = 0;     ///< scans without points (prior kept)
  std::size_t key_scans = 0;
};

/// `odometry`: world ← robot per scan (any frame; only increments are used), or empty for none.
/// Scan 0 is placed at `start`. Throws std::invalid_argument when odometry has another size.
MappingResult MapIncrementally(const std::vector<ScanPoints>& scans, const std::vector<Pose2>& odometry,
                               const Pose2& start, const MappingConfig& config = {});

/// Places a scan's points and laser origin in the world with T_world_robot.
WorldScan ToWorld(const ScanPoints& scan, const Pose2& T_world_robot);

}  // namespace facet::scanmatch
