#include "facet/scanmatch/mapping.hpp"
#include "facet/core/validate.hpp"

#include <Eigen/LU>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

namespace facet::scanmatch {

void Validate(const MappingConfig& config) {
  Validate(config.field);
  Validate(config.match);
  const char* n = "MappingConfig";
  RequireConfig(n, config.pyramid_levels >= 1 && config.pyramid_levels <= 8, "pyramid_levels", config.pyramid_levels,
                "in 1..8");
  RequireConfig(n, config.local_map_scans >= 1, "local_map_scans", double(config.local_map_scans), ">= 1");
  RequireConfig(n, config.key_scan_distance_m >= 0.0, "key_scan_distance_m", config.key_scan_distance_m, ">= 0");
  RequireConfig(n, config.key_scan_angle_rad >= 0.0, "key_scan_angle_rad", config.key_scan_angle_rad, ">= 0");
  const MotionNoise& m = config.motion;
  sensor::Validate(m.odometry);
  RequireConfig(n, m.min_sigma_m > 0.0, "motion.min_sigma_m", m.min_sigma_m, "> 0");
  RequireConfig(n, m.min_sigma_rad > 0.0, "motion.min_sigma_rad", m.min_sigma_rad, "> 0");
  RequireConfig(n, m.no_odometry_sigma_m > 0.0, "motion.no_odometry_sigma_m", m.no_odometry_sigma_m, "> 0");
  RequireConfig(n, m.no_odometry_sigma_rad > 0.0, "motion.no_odometry_sigma_rad", m.no_odometry_sigma_rad, "> 0");
  RequireConfig(n, config.min_score >= 0.0 && config.min_score <= 1.0, "min_score", config.min_score, "in [0, 1]");
}

WorldScan ToWorld(const ScanPoints& scan, const Pose2& T_world_robot) {
  WorldScan w;
  w.origin_world = T_world_robot * scan.laser_origin_robot;
  w.points_world.reserve(scan.points_robot.size());
  for (const auto& p : scan.points_robot) w.points_world.push_back(T_world_robot * p);
  return w;
}

namespace {

/// Covariance of the pose after composing `previous` (covariance P) with `step`, whose noise is
/// `noise` (σ in the robot frame of dx, dy and dθ): F P Fᵀ + R Q Rᵀ, F = ∂(previous ∘ step)/∂previous.
Eigen::Matrix3d Predict(const Eigen::Matrix3d& P, const Pose2& previous, const Pose2& step, double sigma_m,
                        double sigma_rad) {
  const double c = std::cos(previous.theta), s = std::sin(previous.theta);
  const double tx = c * step.x - s * step.y, ty = s * step.x + c * step.y;  // the step in the world frame
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -ty;
  F(1, 2) = tx;
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  Q.diagonal() << sigma_m * sigma_m, sigma_m * sigma_m, sigma_rad * sigma_rad;  // isotropic in x, y: R Q Rᵀ = Q
  return F * P * F.transpose() + Q;
}

}  // namespace

MappingResult MapIncrementally(const std::vector<ScanPoints>& scans, const std::vector<Pose2>& odometry,
                               const Pose2& start, const MappingConfig& config) {
  Validate(config);
  if (!odometry.empty() && odometry.size() != scans.size())
    throw std::invalid_argument("MapIncrementally: " + std::to_string(odometry.size()) + " odometry poses for " +
                                std::to_string(scans.size()) + " scans");
  MappingResult result;
  result.poses.reserve(scans.size());
  std::deque<WorldScan> local;
  FieldPyramid pyramid;
  Pose2 last_key;
  const MotionNoise& noise = config.motion;
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();  // covariance of the last pose (start: fixed)
  for (std::size_t i = 0; i < scans.size(); ++i) {
    // Motion prior: the odometry increment, else the last step repeated.
    MotionPrior prior;
    prior.pose = start;
    if (i > 0) {
      const Pose2& previous = result.poses.back();
      const Pose2 step = !odometry.empty() ? odometry[i - 1].Inverse() * odometry[i]
                         : i > 1          ? result.poses[i - 2].Inverse() * previous
                                          : Pose2();
      prior.pose = previous * step;
      const sensor::OdometryStepSigma sigma = sensor::StepSigma(noise.odometry, step);
      const double sigma_m = odometry.empty() ? noise.no_odometry_sigma_m : std::max(sigma.translation_m, noise.min_sigma_m);
      const double sigma_rad =
          odometry.empty() ? noise.no_odometry_sigma_rad : std::max(sigma.rotation_rad, noise.min_sigma_rad);
      // Without odometry the step is itself estimated from the last two poses; carrying P
      // would let a weak match along a corridor feed back into the next step (the run drifted
      // 0.65 m instead of 0.1 m on the simulated corridor), so the prior is that step's σ alone.
      P = Predict(odometry.empty() ? Eigen::Matrix3d::Zero() : P, previous, step, sigma_m, sigma_rad);
    }
    Pose2 pose = prior.pose;
    if (scans[i].points_robot.empty()) {
      ++result.empty_scans;
    } else if (!local.empty()) {
      prior.information = P.inverse();
      const MatchResult m = MatchScan(pyramid, scans[i].points_robot, prior, config.match);
      if (m.ok() && m.score >= config.min_score) {
        pose = m.T_world_robot;
        P = (prior.information + m.information).inverse();
        P = 0.5 * (P + P.transpose());
        ++result.matched;
      } else {
        ++result.fallbacks;
      }
    }
    result.poses.push_back(pose);
    if (scans[i].points_robot.empty()) continue;
    const Pose2 moved = last_key.Inverse() * pose;
    if (local.empty() || std::hypot(moved.x, moved.y) >= config.key_scan_distance_m ||
        std::abs(moved.theta) >= config.key_scan_angle_rad) {
      local.push_back(ToWorld(scans[i], pose));
      if (local.size() > config.local_map_scans) local.pop_front();
      last_key = pose;
      ++result.key_scans;
      pyramid = BuildFieldPyramid({local.begin(), local.end()}, config.field, config.pyramid_levels);
    }
  }
  return result;
}

}  // namespace facet::scanmatch
